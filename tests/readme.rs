//! The README's examples are executed: every ```` ```console ```` block is a transcript of
//! `$ graspless ...` commands, each followed by an optional `? N` line (the exit code, default 0) and
//! the output, stdout then stderr. The commands run in a scratch copy of `plans/`, `models/` and
//! `examples/`, so files they write land there. In the expected output `[..]` matches any text within
//! a line and a line `...` any number of lines (elapsed times and long tables are masked so).
//! Lines that do not start with `$ graspless` are not run (e.g. a job-array example).

use std::path::{Path, PathBuf};
use std::process::Command;

struct Case {
    line: usize,
    args: Vec<String>,
    code: i32,
    expected: Vec<String>,
}

/// The runnable commands of every console block, with their expected output.
fn cases(readme: &str) -> Vec<Case> {
    let mut cases: Vec<Case> = Vec::new();
    let mut in_block = false;
    let mut current: Option<Case> = None;
    for (i, line) in readme.lines().enumerate() {
        if !in_block {
            in_block = line.trim_end() == "```console";
            continue;
        }
        if line.trim_end() == "```" {
            in_block = false;
            cases.extend(current.take());
            continue;
        }
        if let Some(cmd) = line.strip_prefix("$ ") {
            cases.extend(current.take());
            let args: Vec<String> = cmd.split_whitespace().map(str::to_string).collect();
            current = (args.first().map(String::as_str) == Some("graspless")).then(|| Case {
                line: i + 1,
                args: args[1..].to_vec(),
                code: 0,
                expected: Vec::new(),
            });
        } else if let Some(c) = current.as_mut() {
            match line.strip_prefix("? ").map(str::parse::<i32>) {
                Some(Ok(code)) if c.expected.is_empty() => c.code = code,
                _ => c.expected.push(line.to_string()),
            }
        }
    }
    cases
}

/// Does `got` match the pattern line `want` (`[..]` matches any text)?
fn line_matches(want: &str, got: &str) -> bool {
    let parts: Vec<&str> = want.split("[..]").collect();
    if parts.len() == 1 {
        return want == got;
    }
    let (first, last) = (parts[0], parts[parts.len() - 1]);
    if !got.starts_with(first) || !got[first.len()..].ends_with(last) {
        return false;
    }
    let mut rest = &got[first.len()..got.len() - last.len()];
    for p in &parts[1..parts.len() - 1] {
        match rest.find(p) {
            Some(k) => rest = &rest[k + p.len()..],
            None => return false,
        }
    }
    true
}

/// Do the output lines match the pattern lines (`...` skips any number of lines)?
fn matches(want: &[String], got: &[&str]) -> bool {
    match want.split_first() {
        None => got.is_empty(),
        Some((w, rest)) if w == "..." => (0..=got.len()).any(|k| matches(rest, &got[k..])),
        Some((w, rest)) => {
            got.first().is_some_and(|g| line_matches(w, g)) && matches(rest, &got[1..])
        }
    }
}

fn copy_dir(from: &Path, to: &Path) {
    std::fs::create_dir_all(to).unwrap();
    for e in std::fs::read_dir(from).unwrap() {
        let e = e.unwrap();
        let target = to.join(e.file_name());
        if e.file_type().unwrap().is_dir() {
            copy_dir(&e.path(), &target);
        } else {
            std::fs::copy(e.path(), target).unwrap();
        }
    }
}

#[test]
fn readme_transcripts_are_what_the_tool_prints() {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let readme = std::fs::read_to_string(root.join("README.md")).unwrap();
    let cases = cases(&readme);
    assert!(cases.len() >= 4, "only {} README transcripts", cases.len());
    let work = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("readme");
    let _ = std::fs::remove_dir_all(&work);
    for dir in ["plans", "models", "examples"] {
        copy_dir(&root.join(dir), &work.join(dir));
    }
    let mut failures = Vec::new();
    for c in &cases {
        let out = Command::new(env!("CARGO_BIN_EXE_graspless"))
            .args(&c.args)
            .current_dir(&work)
            .output()
            .unwrap();
        let text = String::from_utf8_lossy(&out.stdout).into_owned()
            + &String::from_utf8_lossy(&out.stderr);
        let got: Vec<&str> = text.lines().collect();
        let code = out.status.code().unwrap_or(-1);
        if code != c.code || !matches(&c.expected, &got) {
            failures.push(format!(
                "README.md:{}: graspless {}\n  exit {code} (README: {})\n--- README\n{}\n--- the tool\n{}",
                c.line,
                c.args.join(" "),
                c.code,
                c.expected.join("\n"),
                text
            ));
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n\n"));
}

#[test]
fn patterns_can_fail() {
    let want: Vec<String> = ["a [..] c", "...", "z"].map(String::from).to_vec();
    assert!(matches(&want, &["a b c", "x", "y", "z"]));
    assert!(matches(&want, &["a  c", "z"]));
    assert!(!matches(&want, &["a b d", "z"]));
    assert!(!matches(&want, &["a b c", "y"]));
    assert!(!line_matches("[..]x[..]y", "yx"));
    assert!(line_matches("[..]x[..]y", "axby"));
}
