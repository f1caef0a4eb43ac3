//! The egui app: a thin layer over [`crate::sim`].

/// The grainbox app shown in the browser and in the native window.
#[derive(Default, serde::Deserialize, serde::Serialize)]
#[serde(default)]
pub struct GrainboxApp {}

impl GrainboxApp {
    /// Creates the app, restoring saved settings when there are any.
    pub fn new(cc: &eframe::CreationContext<'_>) -> Self {
        if let Some(storage) = cc.storage {
            return eframe::get_value(storage, eframe::APP_KEY).unwrap_or_default();
        }
        Self::default()
    }
}

impl eframe::App for GrainboxApp {
    fn save(&mut self, storage: &mut dyn eframe::Storage) {
        eframe::set_value(storage, eframe::APP_KEY, self);
    }

    fn ui(&mut self, ui: &mut egui::Ui, _frame: &mut eframe::Frame) {
        egui::CentralPanel::default().show(ui, |ui| {
            ui.heading("grainbox");
        });
    }
}
