//! Scene files (TOML and JSON): `graspless::io::load_scene`.
#![no_main]
mod harness;

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    let ext = if data.first() == Some(&b'{') {
        "json"
    } else {
        "toml"
    };
    harness::check("scenes", ext, data, graspless::io::load_scene);
});
