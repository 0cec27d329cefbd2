//! Nothing lost: a sweep killed (SIGKILL) or interrupted (SIGINT) leaves no file at its
//! output's name, and `--resume` then writes the file byte for byte as an uninterrupted
//! run (CSV and Parquet, 10⁵ designs); existing files are kept without `--force`; two
//! sweeps cannot write one file; corrupted or truncated parts are refused by name; a
//! sweep says what it will cost before it starts and asks before a long one.

use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

use super::common::{data, etact, run_ok as ok, scratch, write};

/// A spec of the Table 2 V at the drive voltages `values` (e.g. "3, 4"), its one output
/// the displacement, written into `dir`.
fn voltage_spec(dir: &Path, values: &str) -> String {
    write(
        dir,
        "small.json",
        &format!(
            r#"{{"base": "{}", "vary": {{"drive.voltage": {{"values": [{values}]}}}}, "outputs": ["displacement_m"]}}"#,
            data("paper-table2-v.json")
        ),
    )
}

/// Exit 2 with `needle` on one error line.
fn refused(args: &[&str], needle: &str) {
    let out = etact(args);
    let msg = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{args:?}: {msg}");
    let errors: Vec<&str> = msg
        .lines()
        .filter(|l| l.starts_with("etact: error"))
        .collect();
    assert_eq!(errors.len(), 1, "{msg}");
    assert!(errors[0].contains(needle), "{args:?}: {msg}");
}

fn spawn(args: &[&str]) -> Child {
    Command::new(env!("CARGO_BIN_EXE_etact"))
        .args(args)
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .expect("run etact")
}

/// Waits until `path` exists (at most 60 s).
fn wait_for(path: &Path) {
    let t0 = Instant::now();
    while !path.exists() {
        assert!(
            t0.elapsed() < Duration::from_secs(60),
            "{} never appeared",
            path.display()
        );
        std::thread::sleep(Duration::from_millis(5));
    }
}

fn signal(child: &Child, sig: &str) {
    let status = Command::new("kill")
        .args([sig, &child.id().to_string()])
        .status()
        .unwrap();
    assert!(status.success());
}

/// The 10⁵-design Sobol sweep of the shipped data, Pareto flags included.
fn spec(dir: &Path) -> String {
    let text = std::fs::read_to_string(data("sweep-v-100k.json"))
        .unwrap()
        .replace(
            "\"base\": \"paper-table2-v.json\"",
            &format!("\"base\": \"{}\"", data("paper-table2-v.json")),
        )
        .replace(
            "\"outputs\":",
            "\"pareto\": {\"maximize\": [\"displacement_m\"], \"minimize\": [\"rise_time_s\"]}, \"outputs\":",
        );
    write(dir, "s.json", &text)
}

/// SIGKILL after the third segment, then `--resume`: the file equals an uninterrupted
/// run byte for byte; before it, nothing has the output's name, and a run without
/// `--resume` or `--force` says what it found. The same with SIGINT.
#[test]
fn a_killed_sweep_resumes_to_the_same_bytes() {
    let dir = scratch("resume");
    let spec = spec(&dir);
    for ext in ["csv", "parquet"] {
        let whole = dir.join(format!("whole.{ext}"));
        ok(&[
            "sweep",
            "--spec",
            &spec,
            "--out",
            whole.to_str().unwrap(),
            "--threads",
            "1",
        ]);
        for sig in ["-KILL", "-INT"] {
            let out = dir.join(format!("cut{sig}.{ext}"));
            let o = out.to_str().unwrap();
            let partial = dir.join(format!(".cut{sig}.{ext}.partial"));
            let mut child = spawn(&["sweep", "--spec", &spec, "--out", o, "--threads", "1"]);
            wait_for(&partial.join("segment-00000002.parquet"));
            signal(&child, sig);
            let status = child.wait().unwrap();
            assert!(
                !status.success(),
                "{sig}: the sweep finished before the signal"
            );
            assert!(!out.exists(), "{sig}: an interrupted sweep left {o}");
            assert!(partial.is_dir());
            refused(
                &["sweep", "--spec", &spec, "--out", o],
                "--resume continues it",
            );
            let said = ok(&["sweep", "--spec", &spec, "--out", o, "--resume"]);
            assert!(said.contains("resumed from the interrupted run"), "{said}");
            assert_eq!(
                std::fs::read(&whole).unwrap(),
                std::fs::read(&out).unwrap(),
                "{ext} {sig}: the resumed file differs from an uninterrupted run"
            );
            assert!(!partial.exists(), "the segments are removed");
        }
        // Leftovers: none but the files.
        for e in std::fs::read_dir(&dir).unwrap() {
            let name = e.unwrap().file_name().to_string_lossy().into_owned();
            assert!(!name.contains(".tmp"), "temporary file left: {name}");
        }
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// The streamed file equals the table of the in-memory run (Python's), with the same
/// Pareto flags: checked on the CSV, whose rows print every double exactly.
#[test]
fn the_streamed_file_is_the_in_memory_table() {
    let dir = scratch("memory");
    let spec_path = spec(&dir);
    let out = dir.join("s.csv");
    ok(&[
        "sweep",
        "--spec",
        &spec_path,
        "--out",
        out.to_str().unwrap(),
    ]);
    let (spec, base) = etact_explore::Spec::from_file(Path::new(&spec_path)).unwrap();
    let plan = etact_explore::Plan::new(&spec, &base, etact_explore::Purpose::Sweep, None).unwrap();
    let r = plan.run(None, None).unwrap();
    let mut want = Vec::new();
    r.table.write_csv(&mut want, None).unwrap();
    assert_eq!(want, std::fs::read(&out).unwrap());
    let flags = r.table.flags("pareto").unwrap();
    assert!(
        flags.iter().filter(|&&f| f).count() >= 2,
        "a front of several designs"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// Files are kept without --force (sweep, merge), a merge into one of its parts is
/// refused, and a second sweep into a file another one is writing is refused.
#[test]
fn nothing_is_overwritten_without_force() {
    let dir = scratch("force");
    let small = voltage_spec(&dir, "3, 4, 5");
    let out = dir.join("o.csv");
    let o = out.to_str().unwrap();
    ok(&["sweep", "--spec", &small, "--out", o]);
    let before = std::fs::read(&out).unwrap();
    refused(
        &["sweep", "--spec", &small, "--out", o],
        "exists: --force overwrites it",
    );
    assert_eq!(before, std::fs::read(&out).unwrap());
    ok(&["sweep", "--spec", &small, "--out", o, "--force"]);
    let parts: Vec<String> = (1..=2)
        .map(|k| {
            let p = dir.join(format!("p{k}.csv"));
            ok(&[
                "sweep",
                "--spec",
                &small,
                "--out",
                p.to_str().unwrap(),
                "--shard",
                &format!("{k}/2"),
            ]);
            p.to_str().unwrap().to_string()
        })
        .collect();
    refused(
        &[
            "sweep", "merge", &parts[0], &parts[1], "--out", &parts[0], "--force",
        ],
        "is one of the parts",
    );
    let merged = dir.join("m.csv");
    let m = merged.to_str().unwrap();
    ok(&["sweep", "merge", &parts[0], &parts[1], "--out", m]);
    refused(
        &["sweep", "merge", &parts[0], &parts[1], "--out", m],
        "--force overwrites it",
    );
    ok(&[
        "sweep", "merge", &parts[0], &parts[1], "--out", m, "--force",
    ]);
    assert_eq!(std::fs::read(&merged).unwrap(), before, "merged = one run");
    // Two sweeps into one file: the second is refused while the first runs.
    let big = spec(&dir);
    let target = dir.join("two.csv");
    let t = target.to_str().unwrap();
    let mut first = spawn(&["sweep", "--spec", &big, "--out", t, "--threads", "1"]);
    wait_for(&dir.join(".two.csv.partial").join("lock"));
    refused(
        &["sweep", "--spec", &big, "--out", t, "--resume"],
        "another sweep",
    );
    signal(&first, "-KILL");
    let _ = first.wait();
    let _ = std::fs::remove_dir_all(&dir);
}

/// A part truncated, with flipped bytes, or edited (a NaN written into a value) is
/// refused by merge, naming it.
#[test]
fn damaged_parts_are_refused_by_name() {
    let dir = scratch("damaged");
    let spec = write(
        &dir,
        "s.json",
        &format!(
            r#"{{"base": "{}", "vary": {{"drive.voltage": {{"range": [2, 6], "steps": 40}}}},
                "outputs": ["displacement_m", "rise_time_s"], "filter": true,
                "constraints": ["displacement_m >= 1e-6"]}}"#,
            data("paper-table2-v.json")
        ),
    );
    for ext in ["csv", "parquet"] {
        let parts: Vec<PathBuf> = (1..=2)
            .map(|k| {
                let p = dir.join(format!("p{k}.{ext}"));
                ok(&[
                    "sweep",
                    "--spec",
                    &spec,
                    "--out",
                    p.to_str().unwrap(),
                    "--shard",
                    &format!("{k}/2"),
                    "--force",
                ]);
                p
            })
            .collect();
        let bytes = std::fs::read(&parts[1]).unwrap();
        let damaged = dir.join(format!("damaged.{ext}"));
        let d = damaged.to_str().unwrap();
        let merge = |needle: &str| {
            let out = dir.join(format!("m.{ext}"));
            refused(
                &[
                    "sweep",
                    "merge",
                    parts[0].to_str().unwrap(),
                    d,
                    "--out",
                    out.to_str().unwrap(),
                    "--force",
                ],
                needle,
            );
            refused(
                &[
                    "sweep",
                    "merge",
                    parts[0].to_str().unwrap(),
                    d,
                    "--out",
                    out.to_str().unwrap(),
                    "--force",
                ],
                d,
            );
        };
        if ext == "csv" {
            // The last row cut off (a whole row: the file still parses).
            let text = String::from_utf8(bytes.clone()).unwrap();
            let mut lines: Vec<&str> = text.lines().collect();
            lines.pop();
            std::fs::write(&damaged, lines.join("\n") + "\n").unwrap();
            merge("the part recorded");
            // A value replaced by NaN.
            let edited = text.clone();
            let row = edited.lines().nth(3).unwrap().to_string();
            let f: Vec<&str> = row.split(',').collect();
            let mut g = f.clone();
            g[2] = "NaN";
            std::fs::write(&damaged, edited.replace(&row, &g.join(","))).unwrap();
            merge("checksum");
        } else {
            // 40 bytes flipped in the middle.
            let mut b = bytes.clone();
            let mid = b.len() / 2;
            for x in &mut b[mid..mid + 40] {
                *x ^= 0xa5;
            }
            std::fs::write(&damaged, &b).unwrap();
            let out = dir.join("m.parquet");
            let res = etact(&[
                "sweep",
                "merge",
                parts[0].to_str().unwrap(),
                d,
                "--out",
                out.to_str().unwrap(),
                "--force",
            ]);
            let msg = String::from_utf8_lossy(&res.stderr);
            assert_eq!(res.status.code(), Some(2), "{msg}");
            assert!(msg.contains(d), "{msg}");
            // The footer cut off.
            std::fs::write(&damaged, &bytes[..bytes.len() - 100]).unwrap();
            merge("not a readable Parquet file");
        }
        // A missing part.
        let out = dir.join(format!("m.{ext}"));
        refused(
            &[
                "sweep",
                "merge",
                parts[0].to_str().unwrap(),
                "nothere.csv",
                "--out",
                out.to_str().unwrap(),
                "--force",
            ],
            "nothere.csv: no such part",
        );
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// The estimate is always printed (stderr not a terminal here); a grid of 10¹² designs
/// is refused in well under a second, without allocating, unless --yes.
#[test]
fn a_long_sweep_asks_first() {
    let dir = scratch("ask");
    let spec = write(
        &dir,
        "s.json",
        &format!(
            r#"{{"base": "{}", "vary": {{
                "geometry.half_span": {{"range": [100e-6, 400e-6], "steps": 1000}},
                "geometry.beam_width": {{"range": [1.5e-6, 4e-6], "steps": 1000}},
                "geometry.shuttle_width": {{"range": [30e-6, 90e-6], "steps": 1000}},
                "drive.voltage": {{"range": [2, 8], "steps": 1000}}}},
                "outputs": ["displacement_m"]}}"#,
            data("paper-table2-v.json")
        ),
    );
    let out = dir.join("o.csv");
    let t0 = Instant::now();
    let res = etact(&["sweep", "--spec", &spec, "--out", out.to_str().unwrap()]);
    let msg = String::from_utf8_lossy(&res.stderr);
    assert_eq!(res.status.code(), Some(2), "{msg}");
    assert!(msg.contains("estimate: 1000000000000 designs"), "{msg}");
    assert!(msg.contains("--yes runs it anyway"), "{msg}");
    assert!(t0.elapsed() < Duration::from_secs(5), "{:?}", t0.elapsed());
    assert!(!out.exists());
    let small = voltage_spec(&dir, "3, 4");
    let res = etact(&["sweep", "--spec", &small, "--out", out.to_str().unwrap()]);
    assert!(res.status.success());
    assert!(String::from_utf8_lossy(&res.stderr).contains("etact: estimate: 2 designs"));
    let _ = std::fs::remove_dir_all(&dir);
}

/// `validate --force` killed while it computes leaves the report it would replace as it
/// was (the new files are staged beside it); a path under a file and a file are exit 2,
/// the latter without the misleading "--force overwrites".
#[test]
fn an_interrupted_report_leaves_the_old_one() {
    let dir = scratch("report");
    let out = dir.join("rep");
    let o = out.to_str().unwrap();
    ok(&["validate", "--quick", "--no-study", "--out", o]);
    let page = std::fs::read(out.join("index.html")).unwrap();
    let listing = |d: &Path| {
        let mut v: Vec<(String, Vec<u8>)> = std::fs::read_dir(d)
            .unwrap()
            .map(|e| {
                let p = e.unwrap().path();
                (
                    p.file_name().unwrap().to_string_lossy().into_owned(),
                    std::fs::read(&p).unwrap(),
                )
            })
            .collect();
        v.sort();
        v
    };
    let before = listing(&out);
    let mut child = spawn(&["validate", "--quick", "--no-study", "--out", o, "--force"]);
    // Until it has staged a figure.
    let t0 = Instant::now();
    loop {
        let staged = std::fs::read_dir(&dir).unwrap().flatten().any(|e| {
            let n = e.file_name().to_string_lossy().into_owned();
            n.starts_with(".rep.partial-")
                && std::fs::read_dir(e.path()).is_ok_and(|mut d| d.next().is_some())
        });
        if staged {
            break;
        }
        assert!(t0.elapsed() < Duration::from_secs(60), "nothing staged");
        std::thread::sleep(Duration::from_millis(5));
    }
    signal(&child, "-KILL");
    let _ = child.wait();
    assert_eq!(listing(&out), before, "the old report was touched");
    assert_eq!(std::fs::read(out.join("index.html")).unwrap(), page);
    // The next run replaces it, and clears the dead run's staging.
    ok(&["validate", "--quick", "--no-study", "--out", o, "--force"]);
    let left: Vec<String> = std::fs::read_dir(&dir)
        .unwrap()
        .flatten()
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| n.contains("partial"))
        .collect();
    assert!(left.is_empty(), "{left:?}");
    let file = dir.join("afile");
    std::fs::write(&file, "x").unwrap();
    let f = file.to_str().unwrap();
    refused(&["report", "--out", &format!("{f}/sub")], "Not a directory");
    let res = etact(&["validate", "--out", f]);
    assert_eq!(res.status.code(), Some(2));
    let msg = String::from_utf8_lossy(&res.stderr);
    assert!(
        msg.contains("not a directory") && !msg.contains("--force"),
        "{msg}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// `simulate` refuses a drive before its first line (no CSV header alone), its JSON is
/// the document of the whole table (columns, warnings) without holding it, and SIGINT
/// flushes the rows written so far (exit 130).
#[test]
fn simulate_streams_and_flushes() {
    let res = etact(&[
        "simulate",
        "--set",
        r#"drive.waveform={"type":"pulse_train","amplitude":5,"period":2e-3,"duty":0.5,"cycles":100000000}"#,
    ]);
    assert_eq!(
        res.status.code(),
        Some(2),
        "{}",
        String::from_utf8_lossy(&res.stderr)
    );
    assert!(
        res.stdout.is_empty(),
        "{}",
        String::from_utf8_lossy(&res.stdout)
    );
    let j = super::common::json(&etact(&["simulate", "--samples", "7", "--format", "json"]));
    let csv = String::from_utf8(etact(&["simulate", "--samples", "7"]).stdout).unwrap();
    let header: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
    for (k, name) in header.iter().enumerate() {
        let col = j[*name].as_array().unwrap_or_else(|| panic!("{name}"));
        assert_eq!(col.len(), 7, "{name}");
        // The same numbers as the CSV, row by row.
        for (i, line) in csv.lines().skip(1).enumerate() {
            let field = line.split(',').nth(k).unwrap();
            if let (Some(a), Ok(b)) = (col[i].as_f64(), field.parse::<f64>()) {
                assert_eq!(a, b, "{name} row {i}");
            }
        }
    }
    assert!(j["warnings"].is_array());
    // SIGINT in a long FV run: the rows so far are on stdout, whole.
    let child = Command::new(env!("CARGO_BIN_EXE_etact"))
        .args(["simulate", "--solver", "fv", "--samples", "2000000"])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    std::thread::sleep(Duration::from_millis(1500));
    signal(&child, "-INT");
    let out = child.wait_with_output().unwrap();
    assert_eq!(
        out.status.code(),
        Some(130),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = String::from_utf8(out.stdout).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    assert!(lines.len() > 100, "{} lines", lines.len());
    assert!(text.ends_with('\n'), "a row cut in the middle");
    let fields = lines[0].split(',').count();
    assert!(lines.iter().all(|l| l.split(',').count() == fields));
    assert!(String::from_utf8_lossy(&out.stderr).contains("interrupted after"));
}

/// The messages of the cases a careful tester tried: each one line, exit 2, saying what
/// is wrong.
#[test]
fn the_tried_cases_have_clear_messages() {
    let dir = scratch("messages");
    let base = data("paper-table2-v.json");
    let out = dir.join("o.csv");
    let o = out.to_str().unwrap();
    refused(&["summary", "--params", "/dev/zero"], "larger than 64 MiB");
    refused(
        &["sweep", "--spec", "/dev/zero", "--out", o],
        "larger than 64 MiB",
    );
    let spec = |body: &str| write(&dir, "s.json", &format!(r#"{{"base": "{base}", {body}}}"#));
    let one = r#""vary": {"drive.voltage": {"range": [1, 2]}}, "outputs": ["displacement_m"]"#;
    for (sampling, needle) in [
        (r#""sampling": "halton""#, "unknown variant `halton`"),
        (
            r#""sampling": {"method": "sobol", "count": 3}"#,
            "unknown field `count`",
        ),
        (r#""sampling": 7"#, "expected a method name"),
    ] {
        let s = spec(&format!("{one}, {sampling}"));
        refused(&["sweep", "--spec", &s, "--out", o], needle);
    }
    let s = spec(
        r#""vary": {"drive.voltage": {"range": [1, 2], "steps": 4294967296},
            "geometry.half_span": {"range": [1e-4, 2e-4], "steps": 4294967296}},
            "outputs": ["displacement_m"]"#,
    );
    refused(
        &["sweep", "--spec", &s, "--out", o],
        "at most 10000000 points a key",
    );
    // `NUMBER <= OUTPUT` reads as `OUTPUT >= NUMBER`.
    let s = spec(
        r#""vary": {"drive.voltage": {"values": [1, 5]}}, "outputs": ["displacement_m"],
            "constraints": ["1e-6 <= displacement_m"]"#,
    );
    ok(&["sweep", "--spec", &s, "--out", o, "--force"]);
    let text = std::fs::read_to_string(&out).unwrap();
    let feasible: Vec<&str> = text
        .lines()
        .skip(1)
        .map(|l| if l.contains(",true,") { "t" } else { "f" })
        .collect();
    assert_eq!(feasible, ["f", "t"], "{text}");
    // An optimiser asked for 1e8 global points.
    let s = spec(
        r#""vary": {"drive.voltage": {"range": [1, 5]}}, "outputs": ["displacement_m"],
            "objective": {"maximize": "displacement_m"}, "optimizer": {"global": 100000000}"#,
    );
    refused(&["optimize", "--spec", &s], "optimizer.global = 100000000");
    // One part of 1000: the missing ones listed briefly.
    let s =
        spec(r#""vary": {"drive.voltage": {"values": [1, 2, 3]}}, "outputs": ["displacement_m"]"#);
    let part = dir.join("p.csv");
    ok(&[
        "sweep",
        "--spec",
        &s,
        "--out",
        part.to_str().unwrap(),
        "--shard",
        "1/1000",
    ]);
    let res = etact(&[
        "sweep",
        "merge",
        part.to_str().unwrap(),
        "--out",
        dir.join("m.csv").to_str().unwrap(),
    ]);
    let msg = String::from_utf8_lossy(&res.stderr);
    assert_eq!(res.status.code(), Some(2));
    assert!(
        msg.contains("missing shards 2/1000, 3/1000") && msg.contains("(999 in all)"),
        "{msg}"
    );
    assert!(msg.len() < 300, "{msg}");
    let _ = std::fs::remove_dir_all(&dir);
}

/// A temporary output that a run killed while writing the file left beside it (its
/// process gone) is removed by the next run; one of a live process is not.
#[test]
fn dead_runs_temporaries_are_removed() {
    let dir = scratch("temporaries");
    let small = voltage_spec(&dir, "3, 4");
    // No process has a pid above the kernel's pid_max (at most 2²²).
    let dead = dir.join(".o.tmp-99999999.csv");
    let live = dir.join(format!(".o.tmp-{}.csv", std::process::id()));
    std::fs::write(&dead, "half a file").unwrap();
    std::fs::write(&live, "another run's file").unwrap();
    ok(&[
        "sweep",
        "--spec",
        &small,
        "--out",
        dir.join("o.csv").to_str().unwrap(),
    ]);
    assert!(!dead.exists(), "the dead run's temporary is left");
    assert!(live.exists(), "a live process's temporary was removed");
    let _ = std::fs::remove_dir_all(&dir);
}
