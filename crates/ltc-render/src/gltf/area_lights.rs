//! glTF's draft `EXT_lights_area` (KhronosGroup/glTF, extensions/2.0/Vendor/EXT_lights_area):
//! one-sided rectangle and disk lights of uniform luminance, defined in the root extension's `lights`
//! array and placed by the nodes that name one. The gltf crate does not know the extension; its
//! JSON is read here.

use crate::Light;
use glam::{Mat4, Vec3};
use gltf::json::Value;

/// The extension's name, in `extensionsUsed` and on the root and the nodes.
pub(super) const EXTENSION: &str = "EXT_lights_area";

/// One entry of the root extension's `lights`, as the file gives it.
#[derive(Clone, Debug, PartialEq)]
pub(super) struct AreaLightDef {
    name: String,
    kind: String,
    color: Vec3,
    intensity: f32,
    size: f32,
    aspect: f32,
}

/// Reads the root extension's `lights` (none where the file has no such extension). An entry that
/// is not an object is kept as a light of no type, which `place` names in a warning.
pub(super) fn definitions(doc: &gltf::Document) -> Vec<AreaLightDef> {
    let Some(lights) = doc.extension_value(EXTENSION).and_then(|e| e.get("lights")).and_then(Value::as_array)
    else {
        return vec![];
    };
    lights.iter().enumerate().map(|(i, l)| definition(i, l)).collect()
}

fn definition(index: usize, l: &Value) -> AreaLightDef {
    let number = |v: Option<&Value>, default: f32| v.and_then(Value::as_f64).map_or(default, |x| x as f32);
    let color = l.get("color").and_then(Value::as_array).filter(|c| c.len() == 3).map_or(Vec3::ONE, |c| {
        Vec3::new(number(c.first(), 1.0), number(c.get(1), 1.0), number(c.get(2), 1.0))
    });
    AreaLightDef {
        name: l
            .get("name")
            .and_then(Value::as_str)
            .map_or(format!("area light {index}"), |n| format!("area light '{n}'")),
        kind: l.get("type").and_then(Value::as_str).unwrap_or_default().to_string(),
        color,
        intensity: number(l.get("intensity"), 1000.0),
        size: number(l.get("size"), 1.0),
        aspect: number(l.get("rect").and_then(|r| r.get("aspect")), 1.0),
    }
}

/// The index of the area light a node places, if it names one.
pub(super) fn node_light(node: &gltf::Node<'_>) -> Option<Value> {
    node.extension_value(EXTENSION).and_then(|e| e.get("light")).cloned()
}

/// The light a node places under its world transform: centred at its origin, emitting along its
/// −Z, its width along its +X; the size scaled by the largest |component| of its world scale.
/// Returns the light, or the sentence of a warning where it is not drawn.
pub(super) fn place(defs: &[AreaLightDef], index: &Value, world: Mat4) -> Result<Light, String> {
    let Some(def) = index.as_u64().and_then(|i| defs.get(i as usize)) else {
        return Err(format!("a node names {EXTENSION} light {index}, which the file does not define"));
    };
    let name = &def.name;
    // The world scale's components are the lengths of the transform's axes.
    let scale = world
        .x_axis
        .truncate()
        .length()
        .max(world.y_axis.truncate().length())
        .max(world.z_axis.truncate().length());
    let position = world.transform_point3(Vec3::ZERO);
    let direction = world.transform_vector3(Vec3::NEG_Z);
    let x_axis = world.transform_vector3(Vec3::X);
    if !(direction.is_finite() && direction.length_squared() > 1e-20 && x_axis.length_squared() > 1e-20) {
        return Err(format!("{name}'s node transform has no direction; the light is not drawn"));
    }
    let size = def.size * scale;
    let light = match def.kind.as_str() {
        "rect" => Light::rect(position, direction, x_axis, size * def.aspect, size, def.color, def.intensity),
        // `size` is a disk's diameter.
        "disk" => Light::disk(position, direction, 0.5 * size, def.color, def.intensity),
        other => {
            return Err(format!("{name} has type '{other}' (rect or disk expected); the light is not drawn"))
        }
    };
    light.validate().map_err(|e| format!("{name}: {e}; the light is not drawn"))?;
    Ok(light)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_rect_takes_its_size_aspect_and_the_node_scale() {
        let json: Value = gltf::json::deserialize::from_str(
            r#"{"type": "rect", "intensity": 250, "size": 0.5, "rect": {"aspect": 2}, "color": [1, 0.5, 0.25]}"#,
        )
        .expect("json");
        let defs = [definition(0, &json)];
        let world = Mat4::from_scale_rotation_translation(
            Vec3::new(1.0, -3.0, 2.0),
            glam::Quat::from_rotation_x(-std::f32::consts::FRAC_PI_2),
            Vec3::new(0.0, 2.0, 0.0),
        );
        let l = place(&defs, &Value::from(0u64), world).expect("placed");
        let crate::LightKind::Rect { width, height, x_axis } = l.kind else { panic!("a rect") };
        // Size × largest |scale| × aspect, size × largest |scale|.
        assert!((width - 3.0).abs() < 1e-5 && (height - 1.5).abs() < 1e-5, "{width} × {height}");
        assert!((x_axis - Vec3::X).length() < 1e-6);
        assert!((l.direction - Vec3::NEG_Y).length() < 1e-6, "the node's -Z, turned down");
        assert_eq!((l.intensity, l.color), (250.0, Vec3::new(1.0, 0.5, 0.25)));
        assert!(place(&defs, &Value::from(3u64), world).unwrap_err().contains("does not define"));
        let disk =
            [definition(1, &gltf::json::deserialize::from_str(r#"{"type": "sphere"}"#).expect("json"))];
        assert!(place(&disk, &Value::from(0u64), world).unwrap_err().contains("type 'sphere'"));
    }
}
