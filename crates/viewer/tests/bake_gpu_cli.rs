//! `bake-gpu`'s own flags refused before anything is drawn or written: no GPU needed.

use std::process::Command;

/// Runs `bake-gpu` in `dir` with `args`: exit status, stderr.
fn bake_gpu(dir: &std::path::Path, args: &[&str]) -> (i32, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_bake-gpu"))
        .args(args)
        .current_dir(dir)
        .output()
        .unwrap();
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stderr).into(),
    )
}

/// A time the animation does not reach is refused once the bake knows where it ends (exit 2,
/// one line naming `--times` and the end), and so are times that are not numbers; nothing is
/// written, no contact sheet, no .glb.
#[test]
fn times_outside_the_animation_exit_2_naming_the_flag() {
    let d = tempfile::tempdir().unwrap();
    let cases: &[(&[&str], &[&str])] = &[
        (
            &[
                "--duration",
                "0.2",
                "--times",
                "0,0.1,5",
                "--contacts",
                "none",
            ],
            &["--times", "5", "0.200"],
        ),
        (&["--times", "0.1,later"], &["--times", "0.1,later"]),
        (&["--times", ""], &["--times"]),
        (&["--clip", "a.webm"], &["--clip", ".gif"]),
    ];
    for (args, needles) in cases {
        let (code, err) = bake_gpu(d.path(), args);
        assert_eq!(code, 2, "{args:?}: {err}");
        assert_eq!(err.trim_end().lines().count(), 1, "{args:?}: {err:?}");
        for n in *needles {
            assert!(err.contains(n), "{args:?}: {err:?} should mention {n}");
        }
        assert!(
            std::fs::read_dir(d.path()).unwrap().next().is_none(),
            "{args:?} wrote something"
        );
    }
}
