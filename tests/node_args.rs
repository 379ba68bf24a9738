//! `gelsim node`'s namespaces, node name and DDS domain are checked before anything runs: a bad one
//! stops with exit code 2 (as every usage error), an error naming the value, where it came
//! from and the rule, and no recording file.
#[path = "common/process.rs"]
mod process;

use process::{gelsim, scratch, text};
use std::path::Path;
use std::process::Output;

const SCENE: &str = "launch_configs/walker_floor_dark.yaml";

/// `gelsim node ARGS` run in `dir` (so the default recording would go to
/// `dir/recordings`), with ROS_DOMAIN_ID as given (`None`: unset).
fn node_in(dir: &Path, domain_env: Option<&str>, args: &[&str]) -> Output {
    let mut c = gelsim();
    c.current_dir(dir).arg("node").args(args);
    match domain_env {
        Some(v) => c.env("ROS_DOMAIN_ID", v),
        None => c.env_remove("ROS_DOMAIN_ID"),
    };
    c.output().unwrap()
}

/// The run stopped as a usage error, saying every one of `says`, and left `dir` as it
/// was: holding only the files named in `kept`.
fn refused(out: &Output, dir: &Path, says: &[&str], kept: &[&str]) {
    let log = text(out);
    assert_eq!(out.status.code(), Some(2), "{log}");
    for s in says {
        assert!(log.contains(s), "{s:?} not in:\n{log}");
    }
    let mut left: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    left.sort();
    assert_eq!(left, kept, "nothing recorded:\n{log}");
}

#[test]
fn a_bad_namespace_stops_before_anything_is_recorded() {
    let dir = scratch("node_args", "namespace");
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    std::fs::copy(root.join(SCENE), dir.join("my-walker.yaml")).unwrap();
    let kept = ["my-walker.yaml"];
    // The default namespace is the file stem, which is no ROS 2 name here.
    refused(
        &node_in(&dir, None, &["my-walker.yaml"]),
        &dir,
        &[
            r#"namespace "/my-walker" is not a valid ROS 2 name: token "my-walker" has '-'"#,
            "from the scene file name my-walker.yaml: pass --namespace NAME for this scene",
        ],
        &kept,
    );
    // The second of two scenes: which --namespace to give.
    let dark = root.join(SCENE).display().to_string();
    refused(
        &node_in(&dir, None, &[&dark, "my-walker.yaml"]),
        &dir,
        &["this is scene 2 of 2"],
        &kept,
    );
    // Given ones, to the default folder and to a file.
    refused(
        &node_in(&dir, None, &["my-walker.yaml", "--namespace", "2w"]),
        &dir,
        &[
            r#"--namespace 2w: namespace "2w" is not a valid ROS 2 name: token "2w" starts with a digit"#,
        ],
        &kept,
    );
    refused(
        &node_in(
            &dir,
            None,
            &[
                "my-walker.yaml",
                "--namespace",
                "lab/a-b",
                "--record",
                "x.mcap",
            ],
        ),
        &dir,
        &[r#"token "a-b" has '-'"#],
        &kept,
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn the_domain_is_the_flag_or_ros_domain_id_within_0_to_232() {
    let dir = scratch("node_args", "domain");
    let scene = Path::new(env!("CARGO_MANIFEST_DIR")).join(SCENE);
    let scene = scene.to_str().unwrap();
    refused(
        &node_in(&dir, None, &[scene, "--domain-id", "233"]),
        &dir,
        &["'--domain-id <N>': must be an integer in [0, 232]"],
        &[],
    );
    refused(
        &node_in(&dir, Some("233"), &[scene]),
        &dir,
        &["ROS_DOMAIN_ID = 233: must be an integer in [0, 232]"],
        &[],
    );
    refused(
        &node_in(&dir, Some("one"), &[scene]),
        &dir,
        &["ROS_DOMAIN_ID = one: must be an integer in [0, 232]"],
        &[],
    );
    // In range, from the variable; the flag wins over a bad variable (domains 230 and
    // 232 are used by no other test). That the node is then on that domain, a DDS peer
    // checks in tests/ros_node.rs (a_late_subscriber_gets_the_current_state).
    let brief = ["--duration", "0.05", "--no-record"];
    for (env, flag, domain) in [(Some("230"), None, "230"), (Some("x"), Some("232"), "232")] {
        let mut args = vec![scene];
        args.extend(flag.iter().flat_map(|f| ["--domain-id", f]));
        args.extend(brief);
        let out = node_in(&dir, env, &args);
        assert!(out.status.success(), "{}", text(&out));
        assert!(
            text(&out).contains(&format!("ROS 2 node /gelsim on DDS domain {domain}\n")),
            "{}",
            text(&out)
        );
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

/// The node name is one ROS 2 name token; a second node on a domain takes its own.
#[test]
fn the_node_name_is_one_ros_2_token() {
    let dir = scratch("node_args", "node_name");
    let scene = Path::new(env!("CARGO_MANIFEST_DIR")).join(SCENE);
    let scene = scene.to_str().unwrap();
    for (bad, rule) in [("lab/sim", "has '/'"), ("2sim", "starts with a digit")] {
        refused(
            &node_in(&dir, Some("230"), &[scene, "--node-name", bad]),
            &dir,
            &[&format!("'--node-name <NODE_NAME>': {bad:?} {rule}")],
            &[],
        );
    }
    let args = [
        scene,
        "--node-name",
        "lab_sim",
        "--duration",
        "0.05",
        "--no-record",
    ];
    let out = node_in(&dir, Some("230"), &args);
    assert!(out.status.success(), "{}", text(&out));
    assert!(
        text(&out).contains("ROS 2 node /lab_sim on DDS domain 230\n"),
        "{}",
        text(&out)
    );
    std::fs::remove_dir_all(&dir).unwrap();
}
