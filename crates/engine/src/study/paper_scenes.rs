//! The paper's scenes, from their one home: the files in `scenes/paper/`, compiled in so `tvdsim
//! paper` runs from any folder. A study takes its cases from these files and sets only what it
//! studies (a duration, a swept value); the car, driveline, speeds, steer and actuator timing are
//! the files'.

use crate::scene::{Scene, parse_scene};

macro_rules! paper_scenes {
    ($($name:literal),* $(,)?) => {
        /// Every file of `scenes/paper/` (name without `.ron`) and its text.
        pub const PAPER_SCENES: &[(&str, &str)] = &[$(
            ($name, include_str!(concat!(env!("CARGO_MANIFEST_DIR"), "/../../scenes/paper/", $name, ".ron"))),
        )*];
    };
}

paper_scenes!(
    "actuation_ravtvd_0deg_b1",
    "actuation_ravtvd_0deg_b2",
    "actuation_ravtvd_0deg_none",
    "actuation_ravtvd_5deg_b1",
    "actuation_ravtvd_5deg_b2",
    "actuation_ravtvd_5deg_none",
    "actuation_spctvd_0deg_c1",
    "actuation_spctvd_0deg_c2",
    "actuation_spctvd_0deg_none",
    "actuation_spctvd_5deg_c1",
    "actuation_spctvd_5deg_c2",
    "actuation_spctvd_5deg_none",
    "rav_b1_no_steer",
    "rav_b2_no_steer",
    "rav_steer_1deg",
    "rav_steer_3deg",
    "rav_steer_5deg",
    "sa_vs_od_5deg_od",
    "sa_vs_od_5deg_sa",
);

/// The scene of `scenes/paper/<name>.ron`.
///
/// # Panics
/// If there is no such file or it does not load: both are fixed at compile time and checked by
/// this module's tests, so a panic here is a bug of this build, not bad input.
pub fn paper_scene(name: &str) -> Scene {
    let (_, text) = PAPER_SCENES
        .iter()
        .find(|(n, _)| *n == name)
        .unwrap_or_else(|| panic!("scenes/paper/{name}.ron is not compiled in"));
    let path = std::path::PathBuf::from(format!("scenes/paper/{name}.ron"));
    parse_scene(text, &path).unwrap_or_else(|e| panic!("{e}"))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_file_in_scenes_paper_is_compiled_in_and_loads() {
        let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenes/paper");
        let mut on_disk: Vec<String> = std::fs::read_dir(&dir)
            .unwrap()
            .filter_map(|e| {
                let p = e.unwrap().path();
                (p.extension()? == "ron").then(|| p.file_stem().unwrap().to_string_lossy().into())
            })
            .collect();
        on_disk.sort();
        let compiled: Vec<String> = PAPER_SCENES.iter().map(|(n, _)| n.to_string()).collect();
        assert_eq!(compiled, on_disk);
        for (name, _) in PAPER_SCENES {
            assert!(!paper_scene(name).name.is_empty());
        }
    }
}
