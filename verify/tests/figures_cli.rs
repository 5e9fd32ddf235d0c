//! Figures and maps as a reader meets them (issue 18): written atomically and planned with the other
//! outputs, styled so that nothing hides (Fig. 7.6's references each in its component's colour, Ψ on
//! a scale of its data, Fig. 7.9's rotors apart), byte-identical across runs and thread counts, and no
//! progress bar outside a terminal.

use std::path::Path;

use assert_cmd::Command;

fn hoverproof(threads: usize) -> Command {
    let mut c = Command::cargo_bin("hoverproof").unwrap();
    c.env("HOVERPROOF_THESIS", "/work/shared/thesis.txt")
        .env("RAYON_NUM_THREADS", threads.to_string());
    c
}

fn ok(threads: usize, args: &[&str]) -> std::process::Output {
    let o = hoverproof(threads).args(args).output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    o
}

fn read(p: &Path) -> String {
    std::fs::read_to_string(p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

#[test]
fn figures_and_maps_are_byte_identical_across_thread_counts() {
    let d = tempfile::tempdir().unwrap();
    let mut dirs = Vec::new();
    for threads in [1, 2] {
        let sim = d.path().join(format!("sim{threads}"));
        let map = d.path().join(format!("map{threads}"));
        let mc = d.path().join(format!("mc{threads}"));
        ok(
            threads,
            &[
                "simulate",
                "--scenario",
                "7.3.1",
                "--duration",
                "2",
                "--out",
                sim.to_str().unwrap(),
            ],
        );
        ok(
            threads,
            &["gains", "--map", "c2", "--out", map.to_str().unwrap()],
        );
        ok(
            threads,
            &[
                "simulate",
                "--monte-carlo",
                "6",
                "--duration",
                "1",
                "--radius",
                "2",
                "--out",
                mc.to_str().unwrap(),
            ],
        );
        dirs.push((sim, map, mc));
    }
    let (a, b) = (&dirs[0], &dirs[1]);
    for f in [
        "fig_7_6_position",
        "fig_7_7_velocities",
        "fig_7_8_attitude",
        "fig_7_9_inputs",
        "fig_7_10_spurious_force",
    ] {
        let f = format!("{f}.svg");
        assert!(read(&a.0.join(&f)) == read(&b.0.join(&f)), "{f} differs");
    }
    for i in 0..4 {
        let f = format!("c2_{i}.svg");
        assert!(read(&a.1.join(&f)) == read(&b.1.join(&f)), "{f} differs");
    }
    assert!(
        read(&a.2.join("region_of_attraction.svg")) == read(&b.2.join("region_of_attraction.svg"))
    );
    // No temporary file is left beside the figures (drawn in memory, renamed into place).
    for dir in [&a.0, &a.1, &a.2] {
        for e in std::fs::read_dir(dir).unwrap() {
            let name = e.unwrap().file_name().to_string_lossy().into_owned();
            assert!(!name.ends_with(".tmp"), "{name} left in {}", dir.display());
        }
    }
    // Styling a reader would trip on, checked in the SVG text.
    let fig76 = read(&a.0.join("fig_7_6_position.svg"));
    for r in [
        "p_r,x (reference)",
        "p_r,y (reference)",
        "p_r,z (reference)",
    ] {
        assert!(fig76.contains(r), "{r}");
    }
    // The three references are drawn in the three colours of p_x, p_y, p_z, not one grey.
    for colour in ["#1F77B4", "#D62728", "#2CA02C"] {
        assert!(
            fig76.matches(colour).count() >= 2,
            "{colour} only once in Fig. 7.6"
        );
    }
    let fig78 = read(&a.0.join("fig_7_8_attitude.svg"));
    assert!(
        fig78.contains("axis scaled to the data (peak") && fig78.contains("off the scale: Ψ = 1"),
        "Ψ must be on its own scale, the bound named"
    );
    let fig79 = read(&a.0.join("fig_7_9_inputs.svg"));
    assert!(fig79.contains("u1 − ū") && fig79.contains("u4 − ū"));
}

#[test]
fn json_naming_a_figure_is_refused_before_the_run() {
    let d = tempfile::tempdir().unwrap();
    let out = d.path().join("s");
    let o = hoverproof(1)
        .args([
            "simulate",
            "--scenario",
            "7.3.1",
            "--duration",
            "1",
            "--out",
            out.to_str().unwrap(),
            "--json",
        ])
        .arg(out.join("fig_7_6_position.svg"))
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("same file") && err.lines().count() == 1,
        "{err}"
    );
    assert!(!out.join("log.csv").exists(), "refused before the run");
    // Negative control: --no-figures frees the name.
    ok(
        1,
        &[
            "simulate",
            "--scenario",
            "7.3.1",
            "--duration",
            "0.2",
            "--no-figures",
            "--out",
            out.to_str().unwrap(),
            "--json",
            out.join("fig_7_6_position.svg").to_str().unwrap(),
        ],
    );
}

#[test]
fn no_progress_bar_outside_a_terminal() {
    let o = ok(1, &["audit", "--budget", "2"]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        !err.contains("claims ·") && !err.contains('█') && !err.contains('\r'),
        "{err}"
    );
    let o = ok(
        1,
        &[
            "simulate",
            "--monte-carlo",
            "3",
            "--duration",
            "0.5",
            "--out",
            tempfile::tempdir().unwrap().path().to_str().unwrap(),
        ],
    );
    assert!(!String::from_utf8_lossy(&o.stderr).contains("runs ·"));
}
