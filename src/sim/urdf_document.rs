//! Reading a URDF document the way urdfdom reads it (ROS's reference parser, the one behind
//! Pinocchio, MoveIt, RViz and Gazebo's URDF import), into urdf-rs's types for
//! [`crate::sim::urdf`] to check.
//!
//! urdfdom reads the XML element by element: every `<link>`, `<joint>` and top-level `<material>`
//! of `<robot>` in any order; every `<visual>` and `<collision>` of a link, in any order and
//! number; the *first* of each element that occurs once (`<inertial>`, `<origin>`, `<axis>`,
//! `<limit>`, …), the others ignored; elements and attributes it does not know ignored. Its
//! defaults are kept here: no `<origin>` is the identity, no `<axis>` is (1, 0, 0), no
//! `<inertial>` is a massless link, `lower`/`upper` 0 when absent, a mesh's `scale` 1. What it
//! requires is required here, with the element named: a robot's name, a link's or joint's name,
//! a joint's type, parent and child, `<limit>` on revolute and prismatic joints with `effort` and
//! `velocity`, `<mass value>` and all six `<inertia>` moments in an `<inertial>`. A `<visual>` or
//! `<collision>` urdfdom cannot read (an unknown shape such as pybullet's `<plane>`, a mesh
//! `scale` of four numbers) it logs and leaves out; so does this reader, with a warning. One
//! extension is read that urdfdom leaves out: `<capsule radius length>` (the shipped arm's
//! links; Drake and urdf-rs read it too).
//!
//! Errors are one line naming the element ("joint 'elbow': `<limit>` has no velocity attribute").

use roxmltree::Node;

/// A URDF document read as urdfdom reads it, with what it ignored (for the user).
pub struct Document {
    /// The robot.
    pub robot: urdf_rs::Robot,
    /// Elements read past: repeated single elements, of which only the first counts.
    pub warnings: Vec<String>,
}

/// Reads URDF `text`; `Err` is one line naming the element at fault.
pub fn read(text: &str) -> Result<Document, String> {
    let options = roxmltree::ParsingOptions {
        allow_dtd: true,
        ..Default::default()
    };
    // White space (or a byte-order mark) before the XML declaration, which tinyxml2 skips.
    let text = text.trim_start_matches(|c: char| c.is_whitespace() || c == '\u{feff}');
    let doc = roxmltree::Document::parse_with_options(text, options)
        .map_err(|e| format!("malformed XML: {e}"))?;
    let root = doc.root_element();
    if !root.has_tag_name("robot") {
        return Err(format!(
            "the document's element is <{}>, not <robot>",
            root.tag_name().name()
        ));
    }
    let name = root
        .attribute("name")
        .ok_or("<robot> has no name attribute")?;
    let mut warnings = Vec::new();
    let mut materials = Vec::new();
    for m in children(root, "material") {
        let material = material_of(m, "top-level <material>")?;
        if materials
            .iter()
            .any(|other: &urdf_rs::Material| other.name == material.name)
        {
            return Err(format!("material '{}' is defined twice", material.name));
        }
        materials.push(material);
    }
    let links = children(root, "link")
        .map(|l| link_of(l, &mut warnings))
        .collect::<Result<Vec<_>, _>>()?;
    if links.is_empty() {
        return Err("the robot has no <link>".into());
    }
    let joints = children(root, "joint")
        .map(|j| joint_of(j, &mut warnings))
        .collect::<Result<Vec<_>, _>>()?;
    Ok(Document {
        robot: urdf_rs::Robot {
            name: name.to_string(),
            version: root.attribute("version").map(str::to_string),
            links,
            joints,
            materials,
        },
        warnings,
    })
}

/// The child elements of `node` named `tag`.
fn children<'a, 'i>(node: Node<'a, 'i>, tag: &'static str) -> impl Iterator<Item = Node<'a, 'i>> {
    node.children().filter(move |n| n.has_tag_name(tag))
}

/// The first child element named `tag`, as urdfdom reads single elements; a repeated one is
/// noted in `warnings` under `what`.
fn first<'a, 'i>(
    node: Node<'a, 'i>,
    tag: &'static str,
    what: &str,
    warnings: &mut Vec<String>,
) -> Option<Node<'a, 'i>> {
    let mut all = children(node, tag);
    let first = all.next();
    let more = all.count();
    if more > 0 {
        warnings.push(format!(
            "{what} has {} <{tag}> elements; the first is read, as urdfdom reads it",
            more + 1
        ));
    }
    first
}

/// A number as urdfdom's `strToDouble` reads one: the whole string, finite.
fn number(text: &str, what: &str) -> Result<f64, String> {
    match text.trim().parse::<f64>() {
        Ok(v) if v.is_finite() => Ok(v),
        _ => Err(format!("{what} is '{text}', not a finite number")),
    }
}

/// `N` numbers separated by white space.
fn numbers<const N: usize>(text: &str, what: &str) -> Result<[f64; N], String> {
    let parts: Vec<&str> = text.split_whitespace().collect();
    if parts.len() != N {
        return Err(format!(
            "{what} is '{text}': {} numbers where {N} are expected",
            parts.len()
        ));
    }
    let mut out = [0.0; N];
    for (o, p) in out.iter_mut().zip(parts) {
        *o = number(p, what)?;
    }
    Ok(out)
}

/// A required attribute.
fn required<'a>(node: Node<'a, '_>, attribute: &str, what: &str) -> Result<&'a str, String> {
    node.attribute(attribute)
        .ok_or_else(|| format!("{what} has no {attribute} attribute"))
}

/// An optional number attribute, `default` when absent.
fn number_or(node: Node<'_, '_>, attribute: &str, default: f64, what: &str) -> Result<f64, String> {
    node.attribute(attribute)
        .map_or(Ok(default), |v| number(v, &format!("{what} {attribute}")))
}

/// The first `<origin>` of `node` (identity when there is none).
fn origin_of(
    node: Node<'_, '_>,
    what: &str,
    warnings: &mut Vec<String>,
) -> Result<urdf_rs::Pose, String> {
    let Some(o) = first(node, "origin", what, warnings) else {
        return Ok(urdf_rs::Pose::default());
    };
    let vector = |attribute: &str| {
        o.attribute(attribute).map_or(Ok([0.0; 3]), |v| {
            numbers::<3>(v, &format!("{what}: <origin {attribute}>"))
        })
    };
    Ok(urdf_rs::Pose {
        xyz: urdf_rs::Vec3(vector("xyz")?),
        rpy: urdf_rs::Vec3(vector("rpy")?),
    })
}

/// A `<material>`: its name (required) and colour (optional: a material may name one defined at
/// the top level, or a texture, which is not read).
fn material_of(m: Node<'_, '_>, what: &str) -> Result<urdf_rs::Material, String> {
    let name = required(m, "name", &format!("{what}: <material>"))?;
    let color = match children(m, "color")
        .next()
        .and_then(|c| c.attribute("rgba"))
    {
        // urdfdom logs a malformed colour and reads on without it.
        Some(rgba) => numbers::<4>(rgba, "rgba").ok().map(|v| urdf_rs::Color {
            rgba: urdf_rs::Vec4(v),
        }),
        None => None,
    };
    Ok(urdf_rs::Material {
        name: name.to_string(),
        color,
        texture: None,
    })
}

/// A `<geometry>`'s shape: its first child element.
fn geometry_of(node: Node<'_, '_>, what: &str) -> Result<urdf_rs::Geometry, String> {
    let g = children(node, "geometry")
        .next()
        .ok_or_else(|| format!("{what} has no <geometry>"))?;
    let shape = g
        .children()
        .find(|n| n.is_element())
        .ok_or_else(|| format!("{what}: <geometry> holds no shape"))?;
    let what = format!("{what}: <{}>", shape.tag_name().name());
    let attr = |a: &str| required(shape, a, &what).and_then(|v| number(v, &format!("{what} {a}")));
    Ok(match shape.tag_name().name() {
        "box" => urdf_rs::Geometry::Box {
            size: urdf_rs::Vec3(numbers::<3>(
                required(shape, "size", &what)?,
                &format!("{what} size"),
            )?),
        },
        "cylinder" => urdf_rs::Geometry::Cylinder {
            radius: attr("radius")?,
            length: attr("length")?,
        },
        "capsule" => urdf_rs::Geometry::Capsule {
            radius: attr("radius")?,
            length: attr("length")?,
        },
        "sphere" => urdf_rs::Geometry::Sphere {
            radius: attr("radius")?,
        },
        "mesh" => urdf_rs::Geometry::Mesh {
            filename: required(shape, "filename", &what)?.to_string(),
            scale: shape
                .attribute("scale")
                .map(|s| numbers::<3>(s, &format!("{what} scale")).map(urdf_rs::Vec3))
                .transpose()?,
        },
        other => {
            return Err(format!(
                "{what}: unknown shape <{other}> (a URDF shape is box, cylinder, sphere or mesh)"
            ));
        }
    })
}

/// A `<link>`: every `<visual>` and `<collision>`, the first `<inertial>`.
fn link_of(l: Node<'_, '_>, warnings: &mut Vec<String>) -> Result<urdf_rs::Link, String> {
    let name = required(l, "name", "a <link>")?;
    let what = format!("link '{name}'");
    let inertial = match first(l, "inertial", &what, warnings) {
        None => urdf_rs::Inertial::default(),
        Some(i) => inertial_of(i, &format!("{what} <inertial>"), warnings)?,
    };
    let mut visual = Vec::new();
    for (k, v) in children(l, "visual").enumerate() {
        let what = format!("{what} visual {k}");
        let read = |warnings: &mut Vec<String>| -> Result<urdf_rs::Visual, String> {
            let material = match first(v, "material", &what, warnings) {
                Some(m) => Some(material_of(m, &what)?),
                None => None,
            };
            Ok(urdf_rs::Visual {
                name: v.attribute("name").map(str::to_string),
                origin: origin_of(v, &what, warnings)?,
                geometry: geometry_of(v, &what)?,
                material,
            })
        };
        match read(warnings) {
            Ok(v) => visual.push(v),
            Err(e) => warnings.push(format!("{e}; left out, as urdfdom leaves it out")),
        }
    }
    let mut collision = Vec::new();
    for (k, c) in children(l, "collision").enumerate() {
        let what = format!("{what} collision {k}");
        let read = |warnings: &mut Vec<String>| -> Result<urdf_rs::Collision, String> {
            Ok(urdf_rs::Collision {
                name: c.attribute("name").map(str::to_string),
                origin: origin_of(c, &what, warnings)?,
                geometry: geometry_of(c, &what)?,
            })
        };
        match read(warnings) {
            Ok(c) => collision.push(c),
            Err(e) => warnings.push(format!(
                "{e}; left out, as urdfdom leaves it out: the link does not collide there"
            )),
        }
    }
    Ok(urdf_rs::Link {
        name: name.to_string(),
        inertial,
        visual,
        collision,
    })
}

/// An `<inertial>`: `<mass value>` and all six moments of `<inertia>` are required.
fn inertial_of(
    i: Node<'_, '_>,
    what: &str,
    warnings: &mut Vec<String>,
) -> Result<urdf_rs::Inertial, String> {
    let mass = first(i, "mass", what, warnings).ok_or_else(|| format!("{what} has no <mass>"))?;
    let value = number(
        required(mass, "value", &format!("{what} <mass>"))?,
        &format!("{what} mass"),
    )?;
    let t =
        first(i, "inertia", what, warnings).ok_or_else(|| format!("{what} has no <inertia>"))?;
    let moment = |a: &str| {
        required(t, a, &format!("{what} <inertia>")).and_then(|v| number(v, &format!("{what} {a}")))
    };
    Ok(urdf_rs::Inertial {
        origin: origin_of(i, what, warnings)?,
        mass: urdf_rs::Mass { value },
        inertia: urdf_rs::Inertia {
            ixx: moment("ixx")?,
            ixy: moment("ixy")?,
            ixz: moment("ixz")?,
            iyy: moment("iyy")?,
            iyz: moment("iyz")?,
            izz: moment("izz")?,
        },
    })
}

/// A `<joint>`.
fn joint_of(j: Node<'_, '_>, warnings: &mut Vec<String>) -> Result<urdf_rs::Joint, String> {
    let name = required(j, "name", "a <joint>")?;
    let what = format!("joint '{name}'");
    let kind = required(j, "type", &what)?;
    let joint_type = match kind {
        "revolute" => urdf_rs::JointType::Revolute,
        "continuous" => urdf_rs::JointType::Continuous,
        "prismatic" => urdf_rs::JointType::Prismatic,
        "fixed" => urdf_rs::JointType::Fixed,
        "floating" => urdf_rs::JointType::Floating,
        "planar" => urdf_rs::JointType::Planar,
        other => {
            return Err(format!(
                "{what} has type '{other}' (a URDF joint is revolute, continuous, prismatic, fixed, floating or planar)"
            ));
        }
    };
    let link_of = |role: &'static str| -> Result<urdf_rs::LinkName, String> {
        let node = children(j, role)
            .next()
            .ok_or_else(|| format!("{what} has no <{role}>"))?;
        Ok(urdf_rs::LinkName {
            link: required(node, "link", &format!("{what}: <{role}>"))?.to_string(),
        })
    };
    let (parent, child) = (link_of("parent")?, link_of("child")?);
    let moves = !matches!(
        joint_type,
        urdf_rs::JointType::Fixed | urdf_rs::JointType::Floating
    );
    let axis = match first(j, "axis", &what, warnings).and_then(|a| a.attribute("xyz")) {
        Some(xyz) if moves => urdf_rs::Axis {
            xyz: urdf_rs::Vec3(numbers::<3>(xyz, &format!("{what}: <axis xyz>"))?),
        },
        _ => urdf_rs::Axis::default(),
    };
    let limit = match first(j, "limit", &what, warnings) {
        Some(l) => {
            let lw = format!("{what}: <limit>");
            urdf_rs::JointLimit {
                lower: number_or(l, "lower", 0.0, &lw)?,
                upper: number_or(l, "upper", 0.0, &lw)?,
                effort: number(required(l, "effort", &lw)?, &format!("{lw} effort"))?,
                velocity: number(required(l, "velocity", &lw)?, &format!("{lw} velocity"))?,
                ..urdf_rs::JointLimit::default()
            }
        }
        None if matches!(
            joint_type,
            urdf_rs::JointType::Revolute | urdf_rs::JointType::Prismatic
        ) =>
        {
            return Err(format!(
                "{what} is {kind} but has no <limit> (give it <limit lower upper effort velocity>)"
            ));
        }
        None => urdf_rs::JointLimit::default(),
    };
    let dynamics = match first(j, "dynamics", &what, warnings) {
        Some(d) => {
            let dw = format!("{what}: <dynamics>");
            if d.attribute("damping").is_none() && d.attribute("friction").is_none() {
                return Err(format!("{dw} has neither damping nor friction"));
            }
            Some(urdf_rs::Dynamics {
                damping: number_or(d, "damping", 0.0, &dw)?,
                friction: number_or(d, "friction", 0.0, &dw)?,
            })
        }
        None => None,
    };
    let mimic = match first(j, "mimic", &what, warnings) {
        Some(m) => {
            let mw = format!("{what}: <mimic>");
            Some(urdf_rs::Mimic {
                joint: required(m, "joint", &mw)?.to_string(),
                multiplier: Some(number_or(m, "multiplier", 1.0, &mw)?),
                offset: Some(number_or(m, "offset", 0.0, &mw)?),
            })
        }
        None => None,
    };
    Ok(urdf_rs::Joint {
        name: name.to_string(),
        joint_type,
        origin: origin_of(j, &what, warnings)?,
        parent,
        child,
        axis,
        limit,
        calibration: None,
        dynamics,
        mimic,
        safety_controller: None,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    const INERTIAL: &str = r#"<inertial><mass value="1"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial>"#;

    #[test]
    fn visuals_and_collisions_are_read_in_any_order_and_number() {
        let text = format!(
            r#"<robot name="r"><link name="a">
              <visual><geometry><box size="1 1 1"/></geometry></visual>
              <visual><geometry><sphere radius="1"/></geometry></visual>
              {INERTIAL}
              <collision><geometry><sphere radius="2"/></geometry></collision>
              <visual><geometry><cylinder radius="1" length="2"/></geometry></visual>
              <collision><geometry><mesh filename="m.stl" scale="1 2 3"/></geometry></collision>
            </link></robot>"#
        );
        let doc = read(&text).unwrap();
        let link = &doc.robot.links[0];
        assert_eq!(link.visual.len(), 3);
        assert_eq!(link.collision.len(), 2);
        assert_eq!(link.inertial.mass.value, 1.0);
        assert!(doc.warnings.is_empty());
    }

    #[test]
    fn links_joints_and_materials_interleave_and_urdfdoms_defaults_apply() {
        let text = r#"<robot name="r">
          <link name="a"/>
          <joint name="j" type="continuous"><child link="b"/><parent link="a"/></joint>
          <material name="red"><color rgba="1 0 0 1"/></material>
          <link name="b"/>
          <joint name="k" type="revolute"><parent link="b"/><child link="c"/>
            <limit effort="3" velocity="2"/><mimic joint="j"/><dynamics friction="0.1"/></joint>
          <link name="c"/>
        </robot>"#;
        let doc = read(text).unwrap();
        let r = &doc.robot;
        assert_eq!(
            (r.links.len(), r.joints.len(), r.materials.len()),
            (3, 2, 1)
        );
        let (j, k) = (&r.joints[0], &r.joints[1]);
        assert_eq!(j.axis.xyz.0, [1.0, 0.0, 0.0]);
        assert_eq!((j.limit.effort, j.limit.velocity), (0.0, 0.0));
        assert_eq!((k.limit.lower, k.limit.upper), (0.0, 0.0));
        let mimic = k.mimic.as_ref().unwrap();
        assert_eq!((mimic.multiplier, mimic.offset), (Some(1.0), Some(0.0)));
        assert_eq!(k.dynamics.as_ref().unwrap().damping, 0.0);
    }

    #[test]
    fn a_shape_urdfdom_cannot_read_is_left_out_with_a_warning() {
        let text = r#"
<?xml version="1.0"?>
<robot name="r" version="1.2"><link name="a">
  <visual><geometry><cone/></geometry></visual>
  <visual><geometry><mesh filename="m.stl" scale="1 1 1 1"/></geometry></visual>
  <visual><geometry><sphere radius="1"/></geometry></visual>
  <collision><geometry><plane normal="0 0 1"/></geometry></collision>
  <collision><geometry><sphere radius="x"/></geometry></collision>
  <collision><geometry><sphere radius="2"/></geometry></collision>
</link></robot>"#;
        let doc = read(text).unwrap();
        let link = &doc.robot.links[0];
        assert_eq!((link.visual.len(), link.collision.len()), (1, 1));
        let expected = [
            "link 'a' visual 0: <cone>: unknown shape",
            "link 'a' visual 1: <mesh> scale is '1 1 1 1': 4 numbers where 3",
            "link 'a' collision 0: <plane>: unknown shape",
            "link 'a' collision 1: <sphere> radius is 'x', not a finite number",
        ];
        assert_eq!(doc.warnings.len(), expected.len(), "{:?}", doc.warnings);
        for (warning, start) in doc.warnings.iter().zip(expected) {
            assert!(
                warning.starts_with(start) && warning.contains("left out"),
                "{warning}"
            );
        }
    }

    #[test]
    fn a_repeated_single_element_reads_the_first_and_says_so() {
        let text = format!(
            r#"<robot name="r"><link name="a">{INERTIAL}<inertial><mass value="5"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link></robot>"#
        );
        let doc = read(&text).unwrap();
        assert_eq!(doc.robot.links[0].inertial.mass.value, 1.0);
        assert!(
            doc.warnings[0].contains("link 'a' has 2 <inertial>"),
            "{:?}",
            doc.warnings
        );
    }

    #[test]
    fn what_urdfdom_requires_is_named_when_missing() {
        let joint = |body: &str| {
            format!(
                r#"<robot name="r"><link name="a"/><link name="b"/><joint name="elbow" {body}</joint></robot>"#
            )
        };
        for (text, expected) in [
            (r#"<robot><link name="a"/></robot>"#.to_string(), "<robot> has no name"),
            (r#"<robot name="r"/>"#.to_string(), "has no <link>"),
            (r#"<robot name="r"><link/></robot>"#.to_string(), "a <link> has no name"),
            (
                joint(r#"type="revolute"><parent link="a"/><child link="b"/><limit effort="1"/>"#),
                "joint 'elbow': <limit> has no velocity attribute",
            ),
            (
                joint(r#"type="revolute"><parent link="a"/><child link="b"/>"#),
                "joint 'elbow' is revolute but has no <limit>",
            ),
            (joint(r#"type="ball"><parent link="a"/><child link="b"/>"#), "type 'ball'"),
            (joint(r#"type="fixed"><parent link="a"/>"#), "joint 'elbow' has no <child>"),
            (
                joint(r#"type="fixed"><parent link="a"/><child link="b"/><origin xyz="1 2"/>"#),
                "joint 'elbow': <origin xyz> is '1 2': 2 numbers where 3",
            ),
            (
                r#"<robot name="r"><link name="a"><inertial><mass value="1"/><inertia ixx="1"/></inertial></link></robot>"#.to_string(),
                "link 'a' <inertial> <inertia> has no ixy attribute",
            ),
            (
                r#"<robot name="r"><link name="a"><inertial><mass value="nan"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link></robot>"#.to_string(),
                "link 'a' <inertial> mass is 'nan', not a finite number",
            ),
            ("<robot name=\"r\"><link name=\"a\">".to_string(), "malformed XML"),
        ] {
            let err = read(&text).err().unwrap_or_else(|| panic!("accepted: {text}"));
            assert!(err.contains(expected), "{err} (expected '{expected}')");
            assert!(!err.contains('\n'), "{err}");
        }
    }
}
