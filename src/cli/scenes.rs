//! `grainbox scenes`: the built-in scenes and their parameters.

use grainbox_core::ParamKey;

/// Prints every scene with its description and parameters.
pub fn print() {
    for scene in grainbox_core::scenes::all() {
        println!("{}", scene.name);
        println!("  {}", scene.description);
        let p = &scene.params;
        let pairs: Vec<String> = ParamKey::ALL
            .into_iter()
            .map(|k| format!("{}={}", k.name(), p.value(k)))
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
