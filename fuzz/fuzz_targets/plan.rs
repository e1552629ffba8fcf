//! Plan files: `graspless::verify::load_plan` (parse and structural check, as `verify` and `show`
//! begin), then the picture model `show` draws from.
#![no_main]
mod harness;

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    harness::check("plans", "json", data, |p| {
        let plan = graspless::verify::load_plan(p)?;
        graspless::show::View::of(&plan).map(|_| ())
    });
});
