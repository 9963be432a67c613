//! A file browser drawn with egui, so picking a scene needs no system dialog (a native one would
//! need GTK or a desktop portal, which a bare machine or Xvfb lacks).

use std::path::{Path, PathBuf};

use bevy_egui::egui;

/// One line of a folder listing.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Entry {
    /// The file or folder name.
    pub name: String,
    /// Whether it is a folder.
    pub is_dir: bool,
}

/// Sub-folders first, then the files whose extension is one of `extensions`, each sorted by name;
/// hidden entries (a leading dot) are left out.
pub fn list_dir(dir: &Path, extensions: &[&str]) -> std::io::Result<Vec<Entry>> {
    let mut entries = Vec::new();
    for e in std::fs::read_dir(dir)? {
        let e = e?;
        let name = e.file_name().to_string_lossy().into_owned();
        if name.starts_with('.') {
            continue;
        }
        let is_dir = e.path().is_dir();
        let wanted = is_dir
            || Path::new(&name)
                .extension()
                .is_some_and(|x| extensions.iter().any(|w| x.eq_ignore_ascii_case(w)));
        if wanted {
            entries.push(Entry { name, is_dir });
        }
    }
    entries.sort_by(|a, b| b.is_dir.cmp(&a.is_dir).then_with(|| a.name.cmp(&b.name)));
    Ok(entries)
}

/// The browser's state: the folder shown and its listing.
#[derive(Debug, Clone)]
pub struct FileBrowser {
    /// Whether the browser is shown.
    pub open: bool,
    dir: PathBuf,
    dir_text: String,
    extensions: &'static [&'static str],
    listing: Result<Vec<Entry>, String>,
}

impl FileBrowser {
    /// A closed browser in `dir`, listing folders and files with these extensions.
    pub fn new(dir: PathBuf, extensions: &'static [&'static str]) -> Self {
        let mut b = Self {
            open: false,
            dir: PathBuf::new(),
            dir_text: String::new(),
            extensions,
            listing: Ok(Vec::new()),
        };
        b.go_to(dir);
        b
    }

    /// Shows `dir` (an unreadable folder shows why).
    pub fn go_to(&mut self, dir: PathBuf) {
        self.listing =
            list_dir(&dir, self.extensions).map_err(|e| format!("{}: {e}", dir.display()));
        self.dir_text = dir.display().to_string();
        self.dir = dir;
    }

    /// Draws the browser while it is open; returns the file the user picked.
    pub fn show(&mut self, ctx: &egui::Context, title: &str) -> Option<PathBuf> {
        if !self.open {
            return None;
        }
        let mut picked = None;
        let mut go = None;
        let mut open = self.open;
        egui::Window::new(title)
            .open(&mut open)
            .default_size([420.0, 360.0])
            .default_pos([620.0, 120.0])
            .show(ctx, |ui| {
                ui.horizontal(|ui| {
                    if ui.button("up").clicked() {
                        let parent = std::fs::canonicalize(&self.dir)
                            .ok()
                            .and_then(|d| d.parent().map(Path::to_path_buf));
                        go = parent;
                    }
                    let edit = ui.text_edit_singleline(&mut self.dir_text);
                    if edit.lost_focus() && ui.input(|i| i.key_pressed(egui::Key::Enter)) {
                        go = Some(PathBuf::from(&self.dir_text));
                    }
                });
                ui.label(format!("files: {}", self.extensions.join(", ")));
                ui.separator();
                egui::ScrollArea::vertical().show(ui, |ui| match &self.listing {
                    Err(e) => {
                        ui.colored_label(egui::Color32::LIGHT_RED, e);
                    }
                    Ok(entries) if entries.is_empty() => {
                        ui.label("(nothing to open here)");
                    }
                    Ok(entries) => {
                        for e in entries {
                            let label = if e.is_dir {
                                format!("[{}]", e.name)
                            } else {
                                e.name.clone()
                            };
                            if ui.selectable_label(false, label).clicked() {
                                let path = self.dir.join(&e.name);
                                if e.is_dir {
                                    go = Some(path);
                                } else {
                                    picked = Some(path);
                                }
                            }
                        }
                    }
                });
            });
        if let Some(d) = go {
            self.go_to(d);
        }
        self.open = open && picked.is_none();
        picked
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn folders_come_first_then_the_wanted_files_sorted() {
        let dir = tempfile::tempdir().unwrap();
        for f in ["b.ron", "a.RON", "notes.txt", ".hidden.ron", "c.tvdr"] {
            std::fs::write(dir.path().join(f), "x").unwrap();
        }
        std::fs::create_dir(dir.path().join("zz")).unwrap();
        std::fs::create_dir(dir.path().join("aa")).unwrap();
        let names: Vec<_> = list_dir(dir.path(), &["ron"])
            .unwrap()
            .into_iter()
            .map(|e| (e.name, e.is_dir))
            .collect();
        assert_eq!(
            names,
            [
                ("aa".to_string(), true),
                ("zz".to_string(), true),
                ("a.RON".to_string(), false),
                ("b.ron".to_string(), false),
            ]
        );
    }

    #[test]
    fn a_missing_folder_is_an_error_naming_it_not_a_panic() {
        let b = FileBrowser::new(PathBuf::from("/no/such/folder"), &["ron"]);
        let e = b.listing.unwrap_err();
        assert!(e.starts_with("/no/such/folder: "), "{e}");
    }
}
