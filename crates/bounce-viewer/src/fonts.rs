//! egui's default fonts are not available here: the viewer ships DejaVu Sans
//! (`assets/fonts/`, with its licence) and installs it for every text style.

use std::sync::Arc;

const DEJAVU_SANS: &[u8] = include_bytes!("../../../assets/fonts/DejaVuSans.ttf");

pub fn install(ctx: &egui::Context) {
    let mut fonts = egui::FontDefinitions::empty();
    fonts.font_data.insert(
        "dejavu-sans".to_owned(),
        Arc::new(egui::FontData::from_static(DEJAVU_SANS)),
    );
    for family in [egui::FontFamily::Proportional, egui::FontFamily::Monospace] {
        fonts
            .families
            .insert(family, vec!["dejavu-sans".to_owned()]);
    }
    ctx.set_fonts(fonts);
}
