//! `grainbox scenes`: the built-in scenes and their parameters.

use grainbox_core::params::PARAM_KEYS;

/// Prints every scene with its description and parameters.
pub fn print() {
    for scene in grainbox_core::scenes::all() {
        println!("{}", scene.name);
        println!("  {}", scene.description);
        let p = &scene.params;
        let pairs: Vec<String> = PARAM_KEYS
            .iter()
            .filter_map(|k| p.get(k).map(|v| format!("{k}={v}")))
            .collect();
        println!("  {}", pairs.join(" "));
        println!(
            "  (g_eff = {:.1} mm/s², v0 = {:.1} mm/s, Γ = {:.0}, layers = {:.2})",
            p.g_eff(),
            p.v0(),
            p.gamma(),
            p.layers()
        );
        if !scene.members.is_empty() {
            println!("  sweep members: {}", scene.members.len());
            for (label, _) in &scene.members {
                println!("    {label}");
            }
        }
        println!();
    }
}
