//! Task files: `graspless::planner::Task::load` (the model, when one of the repository's, is read
//! too; planning itself is not fuzzed).
#![no_main]
mod harness;

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    harness::check("plans", "toml", data, graspless::planner::Task::load);
});
