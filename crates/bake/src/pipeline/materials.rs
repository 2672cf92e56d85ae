//! The materials the bake knows: their densities, and their looks in the glTF.

use crate::glb::{AlphaMode, Material, Volume};

/// The materials the bake knows: name, density (kg/m³), linear RGBA colour, roughness.
pub(super) const MATERIALS: &[(&str, f64, [f32; 4], f32)] = &[
    ("glass", 2500.0, [0.85, 0.93, 0.95, 1.0], 0.05),
    ("brick", 1900.0, [0.55, 0.22, 0.14, 1.0], 0.9),
    ("concrete", 2400.0, [0.6, 0.6, 0.58, 1.0], 0.95),
    ("frame", 600.0, [0.45, 0.3, 0.18, 1.0], 0.7),
    ("wood", 600.0, [0.5, 0.35, 0.2, 1.0], 0.7),
    ("steel", 7850.0, [0.6, 0.62, 0.65, 1.0], 0.35),
];

/// Index of refraction of soda-lime (window) glass, written as `KHR_materials_ior`.
pub const GLASS_IOR: f32 = 1.52;

/// The glass as a solid (`KHR_materials_volume`): 6 mm thick, as the panes of the built-in
/// scenes (one material serves every pane, so one thickness), faintly green as soda-lime glass
/// is from the iron in it: white light comes out this green after 0.5 m (clear float glass
/// edge-on), so a pane seen head on is all but clear.
pub const GLASS_VOLUME: Volume = Volume {
    thickness: 0.006,
    attenuation_distance: 0.5,
    attenuation_color: [0.8, 0.93, 0.85],
};

/// The shards' broken edges as a solid: light entering an edge crosses the shard, some 5 cm,
/// and comes out green (glass seen edge-on), tinted this much after 5 cm.
pub const INTERIOR_VOLUME: Volume = Volume {
    thickness: 0.05,
    attenuation_distance: 0.05,
    attenuation_color: [0.45, 0.75, 0.55],
};

/// How much light the broken edges let through (`KHR_materials_transmission`): a fifth. A
/// fracture surface is rough (hackle and mist), so most light is scattered back from it: the
/// edges of a broken pane show pale green.
pub const INTERIOR_TRANSMISSION: f32 = 0.2;

/// Index of the shard-side ("interior") material in [`Baked::materials`](super::Baked::materials).
pub(super) const INTERIOR: usize = MATERIALS.len();

/// Index of the floor's material in a document with a floor.
pub(super) const GROUND_MATERIAL: usize = MATERIALS.len() + 1;

/// The index of the material called `name` in [`MATERIALS`] (and in [`materials`]).
pub(super) fn material_index(name: &str) -> Option<usize> {
    MATERIALS.iter().position(|m| m.0 == name)
}

/// Density of material `index` of [`MATERIALS`], kg/m³.
pub(super) fn density(index: usize) -> f64 {
    MATERIALS[index].1
}

/// The names of [`MATERIALS`], comma-separated, for messages.
pub(super) fn known_names() -> String {
    MATERIALS.iter().map(|m| m.0).collect::<Vec<_>>().join(", ")
}

/// The bake's material called `name` (`glass`, `brick`, `concrete`, `frame`, `wood`, `steel`,
/// `glass-interior` for the shards' broken edges, or `ground` for the floor), as it writes it
/// into the glTF.
pub fn material(name: &str) -> Option<Material> {
    materials()
        .into_iter()
        .chain([ground_material()])
        .find(|m| m.name == name)
}

/// Every material the bake writes, in the order of [`Baked::materials`](super::Baked::materials):
/// [`MATERIALS`], then the shards' broken edges at [`INTERIOR`].
///
/// Glass is written as Khronos recommends for transmission: opaque (`alphaMode` `OPAQUE`, base
/// colour alpha 1) with `KHR_materials_transmission` 1, `KHR_materials_volume`
/// ([`GLASS_VOLUME`]) and `KHR_materials_ior` ([`GLASS_IOR`]). A viewer with the extensions
/// draws clear, refracting glass tinted by the base colour and the volume; one without them
/// draws an opaque pale blue-green solid (the base colour). The broken edges are the same glass
/// letting [`INTERIOR_TRANSMISSION`] through, in a stronger green.
pub(super) fn materials() -> Vec<Material> {
    let mut out: Vec<Material> = MATERIALS
        .iter()
        .map(|&(name, _, color, roughness)| {
            let glass = name == "glass";
            Material {
                name: name.into(),
                base_color: color,
                metallic: if name == "steel" { 1.0 } else { 0.0 },
                roughness,
                alpha_mode: AlphaMode::Opaque,
                transmission: glass.then_some(1.0),
                ior: glass.then_some(GLASS_IOR),
                volume: glass.then_some(GLASS_VOLUME),
                // A volume's surface is one side of a closed solid (the pane and each shard
                // are): not double-sided, as KHR_materials_volume has it.
                double_sided: false,
            }
        })
        .collect();
    out.push(Material {
        name: "glass-interior".into(),
        base_color: [0.55, 0.75, 0.7, 1.0],
        metallic: 0.0,
        roughness: 0.3,
        alpha_mode: AlphaMode::Opaque,
        transmission: Some(INTERIOR_TRANSMISSION),
        ior: Some(GLASS_IOR),
        volume: Some(INTERIOR_VOLUME),
        double_sided: false,
    });
    out
}

/// The floor's material, after [`materials`] (at [`GROUND_MATERIAL`]) in a document with a
/// floor.
pub(super) fn ground_material() -> Material {
    Material {
        name: "ground".into(),
        base_color: [0.32, 0.32, 0.3, 1.0],
        metallic: 0.0,
        roughness: 0.95,
        alpha_mode: AlphaMode::Opaque,
        transmission: None,
        ior: None,
        volume: None,
        double_sided: false,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_indices_point_at_their_materials() {
        let all = materials();
        assert_eq!(all.len(), INTERIOR + 1);
        assert_eq!(all[INTERIOR].name, "glass-interior");
        for (i, (name, ..)) in MATERIALS.iter().enumerate() {
            assert_eq!(material_index(name), Some(i));
            assert_eq!(all[i].name, *name);
        }
        assert_eq!(material_index("cheese"), None);
        // The floor's material comes after every other one.
        assert_eq!(GROUND_MATERIAL, all.len());
        assert_eq!(material("ground"), Some(ground_material()));
        assert_eq!(material("glass-interior").as_ref(), all.get(INTERIOR));
    }

    #[test]
    fn densities_are_the_handbook_values() {
        // kg/m³: soda-lime glass, clay brick, normal concrete, softwood, carbon steel.
        for (name, rho) in [
            ("glass", 2500.0),
            ("brick", 1900.0),
            ("concrete", 2400.0),
            ("wood", 600.0),
            ("frame", 600.0),
            ("steel", 7850.0),
        ] {
            assert_eq!(density(material_index(name).unwrap()), rho, "{name}");
        }
    }

    #[test]
    fn glass_is_transmissive_and_steel_metallic() {
        let glass = material("glass").unwrap();
        assert_eq!(glass.transmission, Some(1.0));
        // Opaque for viewers without the extensions: alpha 1, not blended.
        assert_eq!(glass.alpha_mode, AlphaMode::Opaque);
        assert_eq!(glass.base_color[3], 1.0);
        // Soda-lime glass: n = 1.52; the panes of the built-in scenes are 6 mm thick.
        assert_eq!(glass.ior, Some(1.52));
        let volume = glass.volume.unwrap();
        assert_eq!(volume.thickness, 0.006);
        // Faintly green: green passes best, and a 6 mm pane keeps over 99 % of every colour
        // (Beer's law: colour^(thickness / distance)).
        let [r, g, b] = volume.attenuation_color;
        assert!(g > r && g > b, "{:?}", volume.attenuation_color);
        let kept = r.powf(volume.thickness / volume.attenuation_distance);
        assert!(kept > 0.99, "{kept}");
        // The broken edges: greener, a shorter attenuation distance.
        let edge = material("glass-interior").unwrap();
        assert_eq!(edge.alpha_mode, AlphaMode::Opaque);
        assert_eq!(edge.ior, Some(1.52));
        let ev = edge.volume.unwrap();
        assert!(ev.attenuation_distance < volume.attenuation_distance);
        assert!(ev.attenuation_color[0] < r);
        // Closed solids: one-sided, as a volume's surface must be.
        assert!(!glass.double_sided && !edge.double_sided);
        let steel = material("steel").unwrap();
        assert_eq!(steel.metallic, 1.0);
        assert_eq!(steel.alpha_mode, AlphaMode::Opaque);
        assert_eq!(steel.transmission, None);
        assert!(material("brick").is_some_and(|m| m.metallic == 0.0));
    }
}
