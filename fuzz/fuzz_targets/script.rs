//! Script files: `graspless::plan::Script::load`, then the expansion of its motions.
#![no_main]
mod harness;

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    harness::check("examples/scripts", "toml", data, |p| {
        let (script, _) = graspless::plan::Script::load(p)?;
        script.expand(None).map(|_| ())
    });
});
