//! One FMU instance: its model (vehicle or driveline), where it is in FMI's state machine, and its
//! logger. Everything here is safe Rust; [`super::ffi`] turns C calls into these methods.

use std::ffi::CString;
use std::path::{Path, PathBuf};

use tvdsim_engine::scene::{load_scene, parse_scene_file};

use super::driveline::DrivelineModel;
use super::ffi::{CallbackFunctions, Status};
use super::variables::{Causality, Kind, Variable};
use super::vehicle::{VehicleModel, VehicleState};
use super::{ModelError, StepDone};

/// The model an instance runs.
pub enum Model {
    /// The vehicle of the packaged scene.
    Vehicle(Box<VehicleModel>),
    /// The packaged driveline.
    Driveline(Box<DrivelineModel>),
}

/// A saved state (`fmi2FMUstate`).
pub enum Saved {
    /// A vehicle's.
    Vehicle(Box<VehicleState>),
    /// A driveline's.
    Driveline(Box<DrivelineModel>),
}

/// Where an instance is in FMI 2.0's Co-Simulation state machine.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Phase {
    /// After fmi2Instantiate or fmi2Reset: parameters may be set.
    Instantiated,
    /// Between fmi2EnterInitializationMode and fmi2ExitInitializationMode.
    Initialization,
    /// Stepping.
    Stepping,
    /// After fmi2Terminate.
    Terminated,
    /// After an fmi2Error: only fmi2Reset, fmi2FreeInstance and the getters.
    Failed,
}

/// One instance.
pub struct Instance {
    /// The instance name the importer gave, for the log.
    pub name: CString,
    callbacks: CallbackFunctions,
    /// Whether the importer asked for log messages (errors are always logged).
    pub logging_on: bool,
    /// Where it is.
    pub phase: Phase,
    /// Its model.
    pub model: Model,
    /// Time of the last successful communication point (fmi2GetRealStatus).
    pub last_time_s: f64,
}

/// Reads `resources/tvdsim.txt` and the model's file, checking the GUID the importer read from
/// `modelDescription.xml`.
pub fn load_model(resources: &Path, guid: &str) -> Result<Model, String> {
    let meta_path = resources.join("tvdsim.txt");
    let meta = std::fs::read_to_string(&meta_path)
        .map_err(|e| format!("resource {}: {e}", meta_path.display()))?;
    let field = |key: &str| {
        meta.lines()
            .find_map(|l| l.strip_prefix(key).and_then(|r| r.strip_prefix('=')))
            .unwrap_or("")
            .to_string()
    };
    let (kind, packed_guid) = (field("kind"), field("guid"));
    if packed_guid != guid {
        return Err(format!(
            "fmuGUID {guid} is not this FMU's {packed_guid} (from {}): the model description \
             and the resources are of different FMUs",
            meta_path.display()
        ));
    }
    match kind.as_str() {
        "vehicle" => {
            let path = resources.join("scene.ron");
            let scene = load_scene(&path).map_err(|e| format!("resource {e}"))?;
            Ok(Model::Vehicle(Box::new(VehicleModel::new(scene))))
        }
        "driveline" => {
            let path = resources.join("driveline_scene.ron");
            let text = std::fs::read_to_string(&path)
                .map_err(|e| format!("resource {}: {e}", path.display()))?;
            let scene = parse_scene_file(&text, &path).map_err(|e| format!("resource {e}"))?;
            let m = DrivelineModel::new(&scene.driveline).map_err(|e| {
                format!(
                    "resource {}: {}",
                    path.display(),
                    tvdsim_engine::files::error_chain(&*e)
                )
            })?;
            Ok(Model::Driveline(Box::new(m)))
        }
        other => Err(format!(
            "resource {}: kind={other} (allowed: vehicle, driveline)",
            meta_path.display()
        )),
    }
}

/// The folder a `fmuResourceLocation` URI names: `file:///path`, `file:/path` or
/// `file://localhost/path`, percent-escapes decoded (a plain path is taken as it is).
pub fn resource_dir(uri: &str) -> Result<PathBuf, String> {
    let rest = if let Some(r) = uri.strip_prefix("file://localhost/") {
        format!("/{r}")
    } else if let Some(r) = uri.strip_prefix("file://") {
        r.to_string()
    } else if let Some(r) = uri.strip_prefix("file:") {
        r.to_string()
    } else if uri.contains("://") {
        return Err(format!(
            "fmuResourceLocation {uri} (allowed: a file: URI of the unpacked resources folder)"
        ));
    } else {
        uri.to_string()
    };
    let bytes = rest.as_bytes();
    let mut out = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while i < bytes.len() {
        if bytes[i] == b'%'
            && i + 2 < bytes.len() + 1
            && let Some(b) = std::str::from_utf8(bytes.get(i + 1..i + 3).unwrap_or(&[]))
                .ok()
                .and_then(|h| u8::from_str_radix(h, 16).ok())
        {
            out.push(b);
            i += 3;
            continue;
        }
        out.push(bytes[i]);
        i += 1;
    }
    Ok(PathBuf::from(String::from_utf8_lossy(&out).into_owned()))
}

impl Instance {
    /// A new instance of `model`.
    pub fn new(
        name: CString,
        callbacks: CallbackFunctions,
        logging_on: bool,
        model: Model,
    ) -> Self {
        Self {
            name,
            callbacks,
            logging_on,
            phase: Phase::Instantiated,
            model,
            last_time_s: 0.0,
        }
    }

    /// Sends `message` to the importer's logger with `status` (`#` doubled, as FMI 2.0 reserves
    /// `#...#` for value references).
    pub fn log(&self, status: Status, message: &str) {
        let category = match status {
            Status::Ok => "logAll",
            Status::Warning => "logStatusWarning",
            Status::Discard => "logStatusDiscard",
            Status::Error => "logStatusError",
            Status::Fatal => "logStatusFatal",
        };
        if status == Status::Ok && !self.logging_on {
            return;
        }
        log_to(
            &self.callbacks,
            &self.name,
            status,
            category,
            &message.replace('#', "##"),
        );
    }

    /// The variables, in value-reference order.
    pub fn variables(&self) -> &[Variable] {
        match &self.model {
            Model::Vehicle(m) => m.variables(),
            Model::Driveline(m) => m.variables(),
        }
    }

    /// The variable of `vr`, which must be of `kind`.
    pub fn variable(&self, vr: u32, kind: Kind) -> Result<&Variable, ModelError> {
        let vars = self.variables();
        let v = vars.get(vr as usize).ok_or_else(|| {
            ModelError::error(format!(
                "value reference {vr} (allowed: 0 to {})",
                vars.len().saturating_sub(1)
            ))
        })?;
        if v.kind != kind {
            return Err(ModelError::error(format!(
                "value reference {vr} is {} of type {:?}, not {kind:?}",
                v.name, v.kind
            )));
        }
        Ok(v)
    }

    fn started(&self) -> bool {
        matches!(self.phase, Phase::Stepping | Phase::Terminated)
    }

    /// Sets a real variable.
    pub fn set_real(&mut self, vr: u32, value: f64) -> Result<(), ModelError> {
        let causality = self.variable(vr, Kind::Real)?.causality;
        if causality == Causality::Output {
            return Err(self.output_set(vr));
        }
        let started = self.started();
        match &mut self.model {
            Model::Vehicle(m) => m.set_real(vr as usize, value, started),
            Model::Driveline(m) => m.set_real(vr as usize, value, started),
        }
    }

    /// Sets an integer variable.
    pub fn set_integer(&mut self, vr: u32, value: i32) -> Result<(), ModelError> {
        let causality = self.variable(vr, Kind::Integer)?.causality;
        if causality == Causality::Output {
            return Err(self.output_set(vr));
        }
        let started = self.started();
        match &mut self.model {
            Model::Vehicle(m) => m.set_integer(vr as usize, value, started),
            Model::Driveline(m) => m.set_integer(vr as usize, value, started),
        }
    }

    fn output_set(&self, vr: u32) -> ModelError {
        ModelError::error(format!(
            "{} is an output: it cannot be set",
            self.variables()[vr as usize].name
        ))
    }

    /// A real variable's value.
    pub fn get_real(&self, vr: u32) -> Result<f64, ModelError> {
        self.variable(vr, Kind::Real)?;
        Ok(match &self.model {
            Model::Vehicle(m) => m.get_real(vr as usize),
            Model::Driveline(m) => m.get_real(vr as usize),
        })
    }

    /// An integer variable's value.
    pub fn get_integer(&self, vr: u32) -> Result<i32, ModelError> {
        self.variable(vr, Kind::Integer)?;
        Ok(match &self.model {
            Model::Vehicle(m) => m.get_integer(vr as usize),
            Model::Driveline(m) => m.get_integer(vr as usize),
        })
    }

    /// A Boolean variable's value.
    pub fn get_boolean(&self, vr: u32) -> Result<bool, ModelError> {
        self.variable(vr, Kind::Boolean)?;
        Ok(match &self.model {
            Model::Vehicle(m) => m.get_boolean(vr as usize),
            Model::Driveline(_) => false,
        })
    }

    /// fmi2SetupExperiment: where the run starts.
    pub fn setup(&mut self, start_s: f64) -> Result<(), ModelError> {
        match &mut self.model {
            Model::Vehicle(m) => {
                let own = m.time_s();
                if (start_s - own).abs() > 1e-9 {
                    return Err(ModelError::error(format!(
                        "startTime = {start_s} s (allowed: {own} s, the scene's start: its \
                         launch_s before t = 0; the FMU's time is the scene's)"
                    )));
                }
            }
            Model::Driveline(m) => m.set_start(start_s),
        }
        self.last_time_s = start_s;
        Ok(())
    }

    /// fmi2ExitInitializationMode: the model built with the parameters set.
    pub fn initialize(&mut self) -> Result<(), ModelError> {
        match &mut self.model {
            Model::Vehicle(m) => {
                m.initialize()?;
                self.last_time_s = m.time_s();
            }
            Model::Driveline(m) => m.initialize()?,
        }
        Ok(())
    }

    /// fmi2DoStep.
    pub fn do_step(&mut self, t_s: f64, h_s: f64) -> Result<StepDone, ModelError> {
        let done = match &mut self.model {
            Model::Vehicle(m) => {
                let r = m.do_step(t_s, h_s);
                self.last_time_s = m.time_s();
                r?
            }
            Model::Driveline(m) => {
                let r = m.do_step(t_s, h_s)?;
                self.last_time_s = t_s + h_s;
                r
            }
        };
        Ok(done)
    }

    /// fmi2Reset.
    pub fn reset(&mut self) {
        match &mut self.model {
            Model::Vehicle(m) => m.reset(),
            Model::Driveline(m) => m.reset(),
        }
        self.phase = Phase::Instantiated;
    }

    /// fmi2GetFMUstate.
    pub fn save(&self) -> Result<Saved, ModelError> {
        Ok(match &self.model {
            Model::Vehicle(m) => Saved::Vehicle(Box::new(m.save()?)),
            Model::Driveline(m) => Saved::Driveline(m.save()),
        })
    }

    /// fmi2SetFMUstate.
    pub fn restore(&mut self, saved: &Saved) -> Result<(), ModelError> {
        match (&mut self.model, saved) {
            (Model::Vehicle(m), Saved::Vehicle(s)) => {
                m.restore(s)?;
                self.last_time_s = m.time_s();
            }
            (Model::Driveline(m), Saved::Driveline(s)) => m.restore(s),
            _ => {
                return Err(ModelError::error(
                    "the FMU state is of another kind of FMU".into(),
                ));
            }
        }
        Ok(())
    }
}

/// Calls the importer's logger, if it gave one, with the message as a `%s` argument (the
/// logger's message is a printf format).
pub fn log_to(
    callbacks: &CallbackFunctions,
    name: &CString,
    status: Status,
    category: &str,
    message: &str,
) {
    let Some(logger) = callbacks.logger else {
        return;
    };
    let category = CString::new(category).unwrap_or_default();
    let message = CString::new(message.replace('\0', " ")).unwrap_or_default();
    let fmt = c"%s";
    // SAFETY: the logger is the importer's fmi2CallbackLogger; every string is NUL-terminated
    // and lives through the call; `%s` takes the one string argument given.
    unsafe {
        logger(
            callbacks.component_environment,
            name.as_ptr(),
            status as i32,
            category.as_ptr(),
            fmt.as_ptr(),
            message.as_ptr(),
        );
    }
}
