//! URDF models: `graspless::io::load_object` (the reader, the mesh checks, the hull and the mass
//! properties).
#![no_main]
mod harness;

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    harness::check("scenes", "urdf", data, |p| {
        graspless::io::load_object(p, None).map(|_| ())
    });
});
