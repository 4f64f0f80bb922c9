//! Robot descriptions laid out as ROS packages ship them, built from our arm (the vendors' own
//! files are in `tests/real_robots.rs`): our arm exported with every link as a mesh file (STL
//! collisions, OBJ visuals) resolved through a ROS package path, with a two-finger gripper
//! (prismatic + mimic joints, held at zero) and the `<gazebo>`/`<transmission>` tags xacro output
//! carries, loads, swings and makes contact; bad meshes and packages get one line naming the
//! culprit.

use crate::common;

use std::f64::consts::PI;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use nac_sim::sim::mesh::PackagePaths;
use nac_sim::sim::model::RobotModel;

type Tri = [[f64; 3]; 3];

/// Triangles of a URDF primitive in its own frame (cylinders and capsules along Z), `n` segments
/// around.
fn tessellate(g: &urdf_rs::Geometry, n: usize) -> Vec<Tri> {
    let ring = |r: f64, z: f64| -> Vec<[f64; 3]> {
        (0..n)
            .map(|i| {
                let a = 2.0 * PI * i as f64 / n as f64;
                [r * a.cos(), r * a.sin(), z]
            })
            .collect()
    };
    // A closed surface of revolution through rings (radius, z), capped at both ends.
    let revolve = |profile: &[(f64, f64)]| -> Vec<Tri> {
        let rings: Vec<Vec<[f64; 3]>> = profile.iter().map(|&(r, z)| ring(r, z)).collect();
        let mut t = Vec::new();
        for w in rings.windows(2) {
            for i in 0..n {
                let j = (i + 1) % n;
                t.push([w[0][i], w[1][i], w[1][j]]);
                t.push([w[0][i], w[1][j], w[0][j]]);
            }
        }
        let (first, last) = (&rings[0], &rings[rings.len() - 1]);
        let (z0, z1) = (profile[0].1, profile[profile.len() - 1].1);
        for i in 0..n {
            let j = (i + 1) % n;
            t.push([[0.0, 0.0, z0], first[j], first[i]]);
            t.push([[0.0, 0.0, z1], last[i], last[j]]);
        }
        t
    };
    match g {
        urdf_rs::Geometry::Box { size } => {
            let h = [size[0] / 2.0, size[1] / 2.0, size[2] / 2.0];
            let c = |x: f64, y: f64, z: f64| [x * h[0], y * h[1], z * h[2]];
            let quads = [
                [
                    c(-1., -1., -1.),
                    c(-1., 1., -1.),
                    c(1., 1., -1.),
                    c(1., -1., -1.),
                ],
                [
                    c(-1., -1., 1.),
                    c(1., -1., 1.),
                    c(1., 1., 1.),
                    c(-1., 1., 1.),
                ],
                [
                    c(-1., -1., -1.),
                    c(1., -1., -1.),
                    c(1., -1., 1.),
                    c(-1., -1., 1.),
                ],
                [
                    c(-1., 1., -1.),
                    c(-1., 1., 1.),
                    c(1., 1., 1.),
                    c(1., 1., -1.),
                ],
                [
                    c(-1., -1., -1.),
                    c(-1., -1., 1.),
                    c(-1., 1., 1.),
                    c(-1., 1., -1.),
                ],
                [
                    c(1., -1., -1.),
                    c(1., 1., -1.),
                    c(1., 1., 1.),
                    c(1., -1., 1.),
                ],
            ];
            quads
                .iter()
                .flat_map(|q| [[q[0], q[1], q[2]], [q[0], q[2], q[3]]])
                .collect()
        }
        urdf_rs::Geometry::Cylinder { radius, length } => {
            revolve(&[(*radius, -length / 2.0), (*radius, length / 2.0)])
        }
        urdf_rs::Geometry::Capsule { radius, .. } | urdf_rs::Geometry::Sphere { radius } => {
            let half = match g {
                urdf_rs::Geometry::Capsule { length, .. } => length / 2.0,
                _ => 0.0,
            };
            let mut profile = Vec::new();
            for k in 0..=8 {
                let a = -PI / 2.0 + PI / 2.0 * k as f64 / 8.0;
                profile.push((radius * a.cos().max(1e-9), -half + radius * a.sin()));
            }
            for k in 0..=8 {
                let a = PI / 2.0 * k as f64 / 8.0;
                profile.push((radius * a.cos().max(1e-9), half + radius * a.sin()));
            }
            revolve(&profile)
        }
        _ => unreachable!("no meshes in the source URDF"),
    }
}

fn stl(tris: &[Tri]) -> String {
    let mut s = String::from("solid part\n");
    for t in tris {
        s.push_str("  facet normal 0 0 0\n    outer loop\n");
        for v in t {
            let _ = writeln!(s, "      vertex {} {} {}", v[0], v[1], v[2]);
        }
        s.push_str("    endloop\n  endfacet\n");
    }
    s.push_str("endsolid part\n");
    s
}

fn obj(tris: &[Tri]) -> String {
    let mut s = String::new();
    for t in tris {
        for v in t {
            let _ = writeln!(s, "v {} {} {}", v[0], v[1], v[2]);
        }
    }
    for k in 0..tris.len() {
        let _ = writeln!(s, "f {} {} {}", 3 * k + 1, 3 * k + 2, 3 * k + 3);
    }
    s
}

const PACKAGE: &str = "nac_arm_description";

/// Writes the mesh package under `root/PACKAGE` and the URDF (elsewhere, in `root/robot`) that
/// uses it; returns the URDF's path.
fn export(root: &Path) -> PathBuf {
    export_arm(root, true)
}

/// [`export`], with the bat (`with_bat`) or, as an industrial arm comes, without one but with a
/// bare `tool0` flange frame on the hand.
fn export_arm(root: &Path, with_bat: bool) -> PathBuf {
    let mut robot = urdf_rs::read_file(common::arm_urdf()).unwrap();
    if !with_bat {
        robot.links.retain(|l| l.name != "bat");
        robot.joints.retain(|j| j.name != "bat_grip");
    }
    let meshes = root.join(PACKAGE).join("meshes");
    std::fs::create_dir_all(&meshes).unwrap();
    std::fs::write(
        root.join(PACKAGE).join("package.xml"),
        "<package><name>nac_arm_description</name></package>",
    )
    .unwrap();
    for link in &mut robot.links {
        for (k, c) in link.collision.iter_mut().enumerate() {
            let name = format!("{}_collision_{k}.stl", link.name);
            std::fs::write(meshes.join(&name), stl(&tessellate(&c.geometry, 32))).unwrap();
            c.geometry = urdf_rs::Geometry::Mesh {
                filename: format!("package://{PACKAGE}/meshes/{name}"),
                scale: None,
            };
        }
        for (k, v) in link.visual.iter_mut().enumerate() {
            let name = format!("{}_visual_{k}.obj", link.name);
            std::fs::write(meshes.join(&name), obj(&tessellate(&v.geometry, 24))).unwrap();
            v.geometry = urdf_rs::Geometry::Mesh {
                filename: format!("package://{PACKAGE}/meshes/{name}"),
                scale: None,
            };
        }
    }
    let mut text = urdf_rs::write_to_string(&robot).unwrap();
    // A two-finger gripper on the hand (prismatic, the second mimicking the first), in
    // millimetres scaled to metres, and the tags a xacro-generated description carries.
    std::fs::write(
        meshes.join("finger.stl"),
        stl(&tessellate(
            &urdf_rs::Geometry::Box {
                size: urdf_rs::Vec3([10.0, 10.0, 40.0]),
            },
            4,
        )),
    )
    .unwrap();
    // The finger's visual as COLLADA (a 10 × 10 × 40 mm box, tests/fixtures/finger.dae).
    std::fs::copy(
        common::root().join("tests/fixtures/finger.dae"),
        meshes.join("finger.dae"),
    )
    .unwrap();
    let finger = |side: &str, y: f64, mimic: &str| {
        format!(
            r#"<link name="finger_{side}"><inertial><mass value="0.02"/><inertia ixx="3e-6" ixy="0" ixz="0" iyy="3e-6" iyz="0" izz="1e-6"/></inertial>
  <visual><geometry><mesh filename="package://{PACKAGE}/meshes/finger.dae" scale="0.001 0.001 0.001"/></geometry></visual>
  <collision><geometry><mesh filename="package://{PACKAGE}/meshes/finger.stl" scale="0.001 0.001 0.001"/></geometry></collision></link>
<joint name="finger_{side}_joint" type="prismatic"><parent link="hand"/><child link="finger_{side}"/>
  <origin xyz="0.0 {y} -0.06" rpy="0 0 0"/><axis xyz="0 1 0"/><limit lower="0" upper="0.02" effort="20" velocity="0.1"/>{mimic}</joint>
"#
        )
    };
    let tool0 = if with_bat {
        String::new()
    } else {
        r#"<link name="tool0"/>
<joint name="hand_tool0" type="fixed"><parent link="hand"/><child link="tool0"/><origin xyz="0 0 0" rpy="0 0 0"/></joint>
"#
        .to_string()
    };
    // A camera on the torso that pans: revolute, but off the chain to the bat.
    let camera = r#"<link name="camera"><inertial><mass value="0.1"/><inertia ixx="1e-5" ixy="0" ixz="0" iyy="1e-5" iyz="0" izz="1e-5"/></inertial></link>
<joint name="camera_pan" type="revolute"><parent link="torso"/><child link="camera"/><origin xyz="0 0 0.3" rpy="0 0 0"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
"#
    .to_string();
    let extra = [
        camera,
        tool0,
        finger("left", 0.03, ""),
        finger("right", -0.03, r#"<mimic joint="finger_left_joint" multiplier="-1"/>"#),
        r#"<transmission name="elbow_trans"><type>transmission_interface/SimpleTransmission</type><joint name="elbow"><hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface></joint><actuator name="elbow_motor"><mechanicalReduction>1</mechanicalReduction></actuator></transmission>
<gazebo reference="hand"><material>Gazebo/Grey</material></gazebo>
"#
        .to_string(),
    ]
    .concat();
    let end = text.rfind("</robot>").unwrap();
    text.insert_str(end, &extra);
    let dir = root.join("robot");
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("arm_meshes.urdf");
    std::fs::write(&path, text).unwrap();
    path
}

fn swing(dir: &Path, urdf: &Path, package: Option<&Path>, extra: &[&str]) -> std::process::Output {
    let mut args: Vec<String> = vec!["swing".into(), "--urdf".into(), urdf.display().to_string()];
    if !extra.contains(&"--rrd") {
        args.push("--no-rrd".into());
    }
    if let Some(p) = package {
        args.push("--package-path".into());
        args.push(format!("{PACKAGE}={}", p.display()));
    }
    args.extend(extra.iter().map(|s| s.to_string()));
    let refs: Vec<&str> = args.iter().map(String::as_str).collect();
    common::nac_sim(dir, &refs)
}

#[test]
fn an_arm_of_meshes_through_a_package_path_loads_swings_and_hits_the_ball() {
    let tmp = tempfile::tempdir().unwrap();
    let urdf = export(tmp.path());
    let package = tmp.path().join(PACKAGE);

    // The model: meshes everywhere, the gripper held, the tags ignored.
    let mut paths = PackagePaths::default();
    paths.0.insert(PACKAGE.into(), package.clone());
    let model = RobotModel::load(&urdf, &paths).unwrap();
    assert_eq!(
        model.dof(),
        8,
        "the arm's seven and the camera's pan; the gripper is held"
    );
    let held: Vec<String> = model.held().iter().map(ToString::to_string).collect();
    assert_eq!(
        held,
        [
            "finger_left_joint (prismatic)",
            "finger_right_joint (mimics finger_left_joint: locked at 0)"
        ]
    );
    let finger = &model.links()[model.link_index("finger_left").unwrap()];
    let nac_sim::sim::urdf::Geometry::Mesh { mesh } = &finger.collisions[0].geometry else {
        panic!("finger collision is not a mesh");
    };
    // 40 mm × 10 mm × 10 mm after scale 0.001: its reach is half the diagonal.
    assert!(
        (mesh.bounding_radius() - 0.5 * (0.04f64.powi(2) + 2.0 * 0.01f64.powi(2)).sqrt()).abs()
            < 1e-6
    );

    // The scene drives only the chain to the bat: the camera's pan is held too.
    let mut scene = nac_sim::sim::scene::SceneConfig {
        urdf: urdf.clone(),
        package_paths: paths.clone(),
        ..Default::default()
    };
    let loaded = scene.load_robot().unwrap();
    assert_eq!(loaded.model.dof(), 7);
    assert!(
        loaded.model.held().iter().any(
            |h| h.name == "camera_pan" && h.reason == nac_sim::sim::model::HeldReason::OffChain
        ),
        "{:?}",
        loaded.model.held()
    );
    // Bodies: the base, one per driven joint, and the left finger on its simulated slider (the
    // right one mimics it and is locked to the hand, the camera's pan too).
    let groups = nac_sim::sim::model::BodyGroups::of(&loaded.model);
    assert_eq!(groups.body_links.len(), 1 + 7 + 1);
    // Naming the driven joints: one that does not exist is named.
    scene.joints = vec!["elbow".into(), "no_such_joint".into()];
    let err = scene.load_robot().unwrap_err().to_string();
    assert!(
        err.contains("no_such_joint") && err.starts_with("invalid joints:"),
        "{err}"
    );

    // It swings the default demonstration (same joint names) and hits the ball much as the
    // primitive-shaped arm does (6.82 m; the 32-gon hulls are slightly smaller than the shapes).
    let out = swing(tmp.path(), &urdf, Some(&package), &["--summary", "s.json"]);
    assert!(out.status.success(), "{}", common::stderr(&out));
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(stdout.contains("held at zero"), "{stdout}");
    let s: serde_json::Value =
        serde_json::from_slice(&std::fs::read(tmp.path().join("s.json")).unwrap()).unwrap();
    assert_eq!(s["contact"], true, "{s}");
    let d = s["flight_distance_m"].as_f64().unwrap();
    assert!((d - 6.82).abs() < 1.5, "distance {d} m");

    // ROS_PACKAGE_PATH finds the package too, and a recording draws the meshes.
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_nac-sim"))
        .args(["swing", "--urdf", urdf.to_str().unwrap(), "--rrd", "m.rrd"])
        .env("ROS_PACKAGE_PATH", tmp.path())
        .current_dir(tmp.path())
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", common::stderr(&out));
    assert!(std::fs::metadata(tmp.path().join("m.rrd")).unwrap().len() > 100_000);
}

#[test]
fn bad_meshes_and_packages_are_named() {
    let tmp = tempfile::tempdir().unwrap();
    let urdf = export(tmp.path());
    let package = tmp.path().join(PACKAGE);
    let meshes = package.join("meshes");
    std::fs::write(tmp.path().join("swing.rrd"), b"old").unwrap();
    let check = |package: Option<&Path>, culprit: &str| {
        let out = swing(tmp.path(), &urdf, package, &["--rrd", "swing.rrd"]);
        assert_eq!(out.status.code(), Some(2), "{}", common::stderr(&out));
        let err = common::stderr(&out);
        assert_eq!(err.trim().lines().count(), 1, "{err}");
        assert!(err.contains(culprit), "should name {culprit}: {err}");
        assert_eq!(std::fs::read(tmp.path().join("swing.rrd")).unwrap(), b"old");
    };
    // No package path: the package is found beside the URDF's folder, as pybullet finds it…
    let out = swing(tmp.path(), &urdf, None, &[]);
    assert!(out.status.success(), "{}", common::stderr(&out));
    // …and where it is not there either, it is unknown.
    let away = tmp.path().join("elsewhere");
    std::fs::rename(&package, &away).unwrap();
    check(None, &format!("unknown package '{PACKAGE}'"));
    std::fs::rename(&away, &package).unwrap();
    // A mesh file that does not exist.
    let hand = meshes.join("hand_collision_0.stl");
    let saved = std::fs::read(&hand).unwrap();
    std::fs::remove_file(&hand).unwrap();
    check(Some(&package), "hand_collision_0.stl does not exist");
    // A corrupt mesh.
    std::fs::write(&hand, b"solid x\n  facet normal oops\n").unwrap();
    check(Some(&package), "hand_collision_0.stl");
    // An empty one.
    std::fs::write(&hand, b"").unwrap();
    check(Some(&package), "hand_collision_0.stl");
    // A flat one used for collision.
    std::fs::write(
        &hand,
        stl(&[[[0.0, 0.0, 0.0], [0.1, 0.0, 0.0], [0.0, 0.1, 0.0]]]),
    )
    .unwrap();
    check(Some(&package), "spans no volume");
    std::fs::write(&hand, saved).unwrap();
    // A chain from the root to the end link without a joint to drive, and an unknown joint.
    for (extra, culprit) in [
        (
            ["--end-link", "torso"],
            "no revolute or continuous joint between its root and 'torso'",
        ),
        (["--joints", "elbow,wrist_twist"], "no joint 'wrist_twist'"),
    ] {
        let out = swing(tmp.path(), &urdf, Some(&package), &extra);
        assert_eq!(out.status.code(), Some(2), "{}", common::stderr(&out));
        assert!(
            common::stderr(&out).contains(culprit),
            "{}",
            common::stderr(&out)
        );
    }
    let out = swing(tmp.path(), &urdf, Some(&package), &[]);
    assert!(out.status.success(), "{}", common::stderr(&out));
}

#[test]
fn an_arm_without_a_bat_gets_the_standard_bat_at_its_flange() {
    let tmp = tempfile::tempdir().unwrap();
    let urdf = export_arm(tmp.path(), false);
    let package = tmp.path().join(PACKAGE);
    // Without a bat, tool0 (no shapes of its own) receives the standard bat at the default grip,
    // which is where the shipped arm holds it: the swing is nearly the mesh arm's.
    let out = swing(
        tmp.path(),
        &urdf,
        Some(&package),
        &["--end-link", "tool0", "--summary", "s.json"],
    );
    assert!(out.status.success(), "{}", common::stderr(&out));
    let s: serde_json::Value =
        serde_json::from_slice(&std::fs::read(tmp.path().join("s.json")).unwrap()).unwrap();
    assert_eq!(s["contact"], true, "{s}");
    let with_bat = export(&tmp.path().join("b"));
    let out = swing(
        tmp.path(),
        &with_bat,
        Some(&tmp.path().join("b").join(PACKAGE)),
        &["--summary", "b.json"],
    );
    assert!(out.status.success(), "{}", common::stderr(&out));
    let b: serde_json::Value =
        serde_json::from_slice(&std::fs::read(tmp.path().join("b.json")).unwrap()).unwrap();
    // The attached bat sits where the URDF's did: the same bat speed and impact point on it
    // within 2 % and 1 cm (the exported URDF's bat collides as 32-gon hulls, the attached one as
    // the standard bat's exact capsules, so the flights differ by a few tenths of a metre).
    let f = |v: &serde_json::Value, k: &str| v[k].as_f64().unwrap();
    let (vs, vb) = (f(&s, "bat_speed_mps"), f(&b, "bat_speed_mps"));
    assert!((vs - vb).abs() < 0.02 * vb, "bat speed {vs} vs {vb} m/s");
    let (ks, kb) = (f(&s, "impact_from_knob_m"), f(&b, "impact_from_knob_m"));
    assert!(
        (ks - kb).abs() < 0.01,
        "impact {ks} vs {kb} m from the knob"
    );
    // A grip that puts the bat elsewhere changes the swing: the option is used.
    let cfg = tmp.path().join("grip.json");
    std::fs::write(&cfg, r#"{"scene": {"grip": [0.2, 0, 0, 0, 0, 0]}}"#).unwrap();
    let out = swing(
        tmp.path(),
        &urdf,
        Some(&package),
        &[
            "--end-link",
            "tool0",
            "--config",
            cfg.to_str().unwrap(),
            "--summary",
            "g.json",
        ],
    );
    assert!(out.status.success(), "{}", common::stderr(&out));
    let g: serde_json::Value =
        serde_json::from_slice(&std::fs::read(tmp.path().join("g.json")).unwrap()).unwrap();
    assert_ne!(g["impact_from_knob_m"], s["impact_from_knob_m"], "{g}");
}

#[test]
fn a_generated_demonstration_swings_a_foreign_arm_into_the_ball_and_learning_improves_it() {
    let tmp = tempfile::tempdir().unwrap();
    let urdf = export_arm(tmp.path(), false);
    let package = tmp.path().join(PACKAGE);
    let p = tmp.path();
    let pkg = format!("{PACKAGE}={}", package.display());
    let out = common::nac_sim(
        p,
        &[
            "demo",
            "--urdf",
            urdf.to_str().unwrap(),
            "--end-link",
            "tool0",
            "--package-path",
            &pkg,
            "--out",
            "d.json",
        ],
    );
    assert!(out.status.success(), "{}", common::stderr(&out));
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(stdout.contains("checked swing    contact"), "{stdout}");
    // The demonstration drives the arm's seven joints (not the gripper's) over 0.8 s at 500 Hz.
    let demo: serde_json::Value =
        serde_json::from_slice(&std::fs::read(p.join("d.json")).unwrap()).unwrap();
    assert_eq!(demo["joint_names"].as_array().unwrap().len(), 7);
    assert_eq!(demo["time_s"].as_array().unwrap().len(), 401);
    let out = swing(
        p,
        &urdf,
        Some(&package),
        &[
            "--end-link",
            "tool0",
            "--demo",
            "d.json",
            "--summary",
            "s.json",
        ],
    );
    assert!(out.status.success(), "{}", common::stderr(&out));
    let s: serde_json::Value =
        serde_json::from_slice(&std::fs::read(p.join("s.json")).unwrap()).unwrap();
    assert_eq!(s["contact"], true);
    let initial = s["flight_distance_m"].as_f64().unwrap();

    // A short learning run from it goes further.
    let config = serde_json::json!({
        "swing": {
            "scene": {
                "urdf": urdf,
                "end_link": "tool0",
                "package_paths": { PACKAGE: package },
            },
            "demonstration": p.join("d.json"),
        }
    });
    std::fs::write(p.join("c.json"), config.to_string()).unwrap();
    let out = common::nac_sim(
        p,
        &[
            "baseball",
            "--config",
            "c.json",
            "--episodes",
            "150",
            "--no-rrd",
            "--summary",
            "b.json",
        ],
    );
    assert!(out.status.success(), "{}", common::stderr(&out));
    let b: serde_json::Value =
        serde_json::from_slice(&std::fs::read(p.join("b.json")).unwrap()).unwrap();
    let (start, end) = (
        b["initial_distance_m"].as_f64().unwrap(),
        b["final_distance_m"].as_f64().unwrap(),
    );
    assert!((start - initial).abs() < 1e-9, "{start} vs {initial}");
    eprintln!(
        "generated demo: bat {} m/s, {initial} m; after 150 episodes {end} m",
        s["bat_speed_mps"]
    );
    assert!(end > start + 2.0, "learning: {start} → {end} m");

    // The same run configured by flags instead of a file: the same effective configuration.
    let print = |args: &[&str]| {
        let out = common::nac_sim(p, args);
        assert!(out.status.success(), "{}", common::stderr(&out));
        let mut config: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
        // Paths are absolute in one and as given in the other: compare their targets.
        let demo = config["swing"]["demonstration"]
            .as_str()
            .unwrap()
            .to_string();
        config["swing"]["demonstration"] = p.join(demo).canonicalize().unwrap().to_str().into();
        config
    };
    let by_file = print(&["baseball", "--config", "c.json", "--print-config"]);
    let by_flags = print(&[
        "baseball",
        "--urdf",
        urdf.to_str().unwrap(),
        "--end-link",
        "tool0",
        "--package-path",
        &pkg,
        "--demo",
        "d.json",
        "--print-config",
    ]);
    assert_eq!(by_file, by_flags);

    // An arm mounted out of reach of the ball is told so.
    std::fs::write(
        p.join("far.json"),
        r#"{"scene": {"mount_position": [0, 5, 1.4]}}"#,
    )
    .unwrap();
    let out = common::nac_sim(
        p,
        &["demo", "--config", "far.json", "--out", "far_demo.json"],
    );
    assert_eq!(out.status.code(), Some(2), "{}", common::stderr(&out));
    assert!(
        common::stderr(&out).contains("mount_position"),
        "{}",
        common::stderr(&out)
    );
    assert!(!p.join("far_demo.json").exists());
}

#[test]
fn a_foreign_arm_without_a_demonstration_gets_one_generated() {
    let tmp = tempfile::tempdir().unwrap();
    let urdf = export_arm(tmp.path(), false);
    let package = tmp.path().join(PACKAGE);
    // The default demonstration is the shipped arm's: with its joints renamed, as another
    // vendor's arm would name them, `swing` generates one for the arm instead.
    let text = std::fs::read_to_string(&urdf)
        .unwrap()
        .replace("\"elbow\"", "\"joint_4\"");
    std::fs::write(&urdf, text).unwrap();
    let out = swing(
        tmp.path(),
        &urdf,
        Some(&package),
        &["--end-link", "tool0", "--summary", "s.json"],
    );
    assert!(out.status.success(), "{}", common::stderr(&out));
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(stdout.contains("generated for this arm"), "{stdout}");
    let s: serde_json::Value =
        serde_json::from_slice(&std::fs::read(tmp.path().join("s.json")).unwrap()).unwrap();
    assert_eq!(s["contact"], true, "{s}");
}

#[test]
fn an_automatic_mount_puts_the_ball_within_reach_of_a_foreign_arm() {
    let tmp = tempfile::tempdir().unwrap();
    let urdf = export_arm(tmp.path(), false);
    let package = tmp.path().join(PACKAGE);
    let config = serde_json::json!({
        "scene": {
            "urdf": urdf,
            "end_link": "tool0",
            "auto_mount": true,
            // Far away: auto_mount replaces it.
            "mount_position": [0.0, 5.0, 1.4],
            "package_paths": { PACKAGE: package },
        }
    });
    std::fs::write(tmp.path().join("auto.json"), config.to_string()).unwrap();
    let out = common::nac_sim(
        tmp.path(),
        &["demo", "--config", "auto.json", "--out", "d.json"],
    );
    assert!(out.status.success(), "{}", common::stderr(&out));
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        stdout.contains("mount (auto)") && stdout.contains("checked swing    contact"),
        "{stdout}"
    );
}
