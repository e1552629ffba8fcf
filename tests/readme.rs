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

/// The rows of the README table whose header starts with `header`, as trimmed cells.
fn table_rows(readme: &str, header: &str) -> Vec<Vec<String>> {
    let lines: Vec<&str> = readme.lines().collect();
    let start = lines
        .iter()
        .position(|l| l.starts_with(header))
        .unwrap_or_else(|| panic!("README has no table {header}"));
    lines[start + 2..]
        .iter()
        .take_while(|l| l.starts_with("| "))
        .map(|l| {
            l.trim_matches('|')
                .split('|')
                .map(|c| c.trim().to_string())
                .collect()
        })
        .collect()
}

/// The README's tables of the `plans/` tasks say what the plan files in `plans/` say (which
/// `tests/plans.rs` compares with what the planner writes today): the *Speed* table's expanded
/// states, LPs, execution rounds and cost, one row per task; the agreement table's "model executes"
/// and first flagged step, one row per feasible plan (its replay column is the replay's).
#[test]
fn readme_tables_are_the_plans() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let readme = std::fs::read_to_string(root.join("README.md")).unwrap();
    let mut tasks: Vec<String> = std::fs::read_dir(root.join("plans"))
        .unwrap()
        .filter_map(|e| {
            let name = e.unwrap().file_name().into_string().unwrap();
            name.strip_suffix(".toml").map(str::to_string)
        })
        .collect();
    tasks.sort();
    let plan = |task: &str| -> serde_json::Value {
        let path = root.join(format!("plans/{task}.plan.json"));
        serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
    };
    let speed = table_rows(&readme, "| task | candidates |");
    let names: Vec<&str> = speed.iter().map(|r| r[0].as_str()).collect();
    assert_eq!(names, tasks, "the Speed table's tasks");
    let mut feasible = Vec::new();
    for row in &speed {
        let summary = plan(&row[0])["summary"].clone();
        let count = |key: &str| summary[key].as_u64().unwrap_or(0).to_string();
        assert_eq!(row[8], count("expanded"), "{}: expanded", row[0]);
        assert_eq!(row[9], count("lp_solves"), "{}: LPs", row[0]);
        assert_eq!(row[5], count("execution_rounds"), "{}: rounds", row[0]);
        let cost = summary["cost"]
            .as_f64()
            .map_or("-".to_string(), |c| format!("{c:.4}"));
        assert_eq!(row[10], cost, "{}: cost", row[0]);
        if summary["cost"].is_f64() {
            feasible.push(row[0].clone());
        }
    }
    let agreement = table_rows(&readme, "| plan | replay follows | model executes |");
    let names: Vec<&String> = agreement.iter().map(|r| &r[0]).collect();
    assert_eq!(
        names,
        feasible.iter().collect::<Vec<_>>(),
        "the agreement table's plans"
    );
    for row in &agreement {
        let failing: Vec<u64> = plan(&row[0])["steps"]
            .as_array()
            .unwrap()
            .iter()
            .filter(|s| s["execution"]["executes"] == serde_json::Value::Bool(false))
            .map(|s| s["index"].as_u64().unwrap())
            .collect();
        let executes = if failing.is_empty() { "yes" } else { "no" };
        assert_eq!(row[2], executes, "{}: model executes", row[0]);
        match failing.first() {
            None => assert_eq!(row[3], "-", "{}: first flagged step", row[0]),
            Some(k) => assert!(
                row[3].starts_with(&format!("{k}:")),
                "{}: first flagged step {k}, the table says {}",
                row[0],
                row[3]
            ),
        }
    }
}
