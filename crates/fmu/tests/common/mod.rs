//! Calling the exported FMI functions from Rust, as an importer does: an unpacked FMU in a
//! temporary folder, a logger that keeps the messages, and small safe wrappers.

#![allow(dead_code)]

use std::ffi::{CStr, CString, c_char, c_int, c_void};
use std::path::Path;
use std::sync::Mutex;

use tvdsim_engine::scene::Scene;
use tvdsim_fmu::FmuKind;
use tvdsim_fmu::ffi::{self, CallbackFunctions, Component, Logger, Status};

/// The messages an instance logged: (status, message).
pub type Log = Mutex<Vec<(c_int, String)>>;

/// The logger, without C's `...`: Rust cannot define a variadic function, but on x86-64 and
/// aarch64 Linux a variadic call passes its pointer arguments as a fixed one with one more
/// argument does, and the FMU always calls the logger with `"%s"` and one string.
unsafe extern "C" fn capture(
    env: *mut c_void,
    _name: *const c_char,
    status: c_int,
    _category: *const c_char,
    fmt: *const c_char,
    arg: *const c_char,
) {
    // SAFETY: env is the test's Log; the FMU passes "%s" and a NUL-terminated message.
    unsafe {
        let log = &*(env as *const Log);
        let fmt = CStr::from_ptr(fmt).to_string_lossy();
        assert_eq!(fmt, "%s", "the FMU's message format");
        let msg = CStr::from_ptr(arg).to_string_lossy().into_owned();
        log.lock().unwrap().push((status, msg));
    }
}

fn logger() -> Logger {
    let f: unsafe extern "C" fn(
        *mut c_void,
        *const c_char,
        c_int,
        *const c_char,
        *const c_char,
        *const c_char,
    ) = capture;
    // SAFETY: see `capture`.
    unsafe { std::mem::transmute(f) }
}

/// An unpacked FMU and its GUID.
pub struct Unpacked {
    pub dir: tempfile::TempDir,
    pub guid: String,
}

pub fn unpack(kind: &FmuKind) -> Unpacked {
    let dir = tempfile::tempdir().unwrap();
    let guid = tvdsim_fmu::write_unpacked(kind, dir.path()).unwrap();
    Unpacked { dir, guid }
}

pub fn scene(path: &str) -> Scene {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    tvdsim_engine::scene::load_scene(&root.join(path)).unwrap()
}

/// One instance.
pub struct Fmu {
    pub c: Component,
    pub log: Box<Log>,
    names: Vec<String>,
}

impl Fmu {
    /// Instantiates the unpacked FMU; `Err` holds the log when it refuses.
    pub fn new(u: &Unpacked) -> Result<Self, Vec<(c_int, String)>> {
        Self::with(u.dir.path(), &u.guid, 1, &names_of(u))
    }

    pub fn with(
        dir: &Path,
        guid: &str,
        fmu_type: c_int,
        names: &[String],
    ) -> Result<Self, Vec<(c_int, String)>> {
        let log: Box<Log> = Box::default();
        let callbacks = CallbackFunctions {
            logger: Some(logger()),
            allocate_memory: None,
            free_memory: None,
            step_finished: None,
            component_environment: &*log as *const Log as *mut c_void,
        };
        let uri = CString::new(format!("file://{}", dir.join("resources").display())).unwrap();
        let guid = CString::new(guid).unwrap();
        let name = CString::new("test").unwrap();
        // SAFETY: every pointer lives through the call; the callbacks are copied.
        let c = unsafe {
            ffi::fmi2Instantiate(
                name.as_ptr(),
                fmu_type,
                guid.as_ptr(),
                uri.as_ptr(),
                &callbacks,
                0,
                0,
            )
        };
        if c.is_null() {
            return Err(log.lock().unwrap().clone());
        }
        Ok(Self {
            c,
            log,
            names: names.to_vec(),
        })
    }

    pub fn vr(&self, name: &str) -> u32 {
        self.names
            .iter()
            .position(|n| n == name)
            .unwrap_or_else(|| panic!("no variable {name}")) as u32
    }

    pub fn last_log(&self) -> String {
        self.log
            .lock()
            .unwrap()
            .last()
            .map(|m| m.1.clone())
            .unwrap_or_default()
    }

    pub fn start(&self, t0: f64) -> c_int {
        // SAFETY: c is live.
        unsafe {
            let s = ffi::fmi2SetupExperiment(self.c, 0, 0.0, t0, 0, 0.0);
            if s != 0 {
                return s;
            }
            let s = ffi::fmi2EnterInitializationMode(self.c);
            if s != 0 {
                return s;
            }
            ffi::fmi2ExitInitializationMode(self.c)
        }
    }

    pub fn set(&self, name: &str, v: f64) -> c_int {
        let vr = self.vr(name);
        // SAFETY: one value reference, one value.
        unsafe { ffi::fmi2SetReal(self.c, &vr, 1, &v) }
    }

    pub fn set_int(&self, name: &str, v: c_int) -> c_int {
        let vr = self.vr(name);
        // SAFETY: one value reference, one value.
        unsafe { ffi::fmi2SetInteger(self.c, &vr, 1, &v) }
    }

    pub fn get(&self, name: &str) -> f64 {
        let vr = self.vr(name);
        let mut v = f64::NAN;
        // SAFETY: one value reference, one value.
        let s = unsafe { ffi::fmi2GetReal(self.c, &vr, 1, &mut v) };
        assert_eq!(s, 0, "fmi2GetReal {name}: {}", self.last_log());
        v
    }

    pub fn get_int(&self, name: &str) -> c_int {
        let vr = self.vr(name);
        let mut v = -1;
        // SAFETY: one value reference, one value.
        let s = unsafe { ffi::fmi2GetInteger(self.c, &vr, 1, &mut v) };
        assert_eq!(s, 0, "fmi2GetInteger {name}: {}", self.last_log());
        v
    }

    pub fn step(&self, t: f64, h: f64) -> c_int {
        // SAFETY: c is live.
        unsafe { ffi::fmi2DoStep(self.c, t, h, 1) }
    }

    pub fn reset(&self) -> c_int {
        // SAFETY: c is live.
        unsafe { ffi::fmi2Reset(self.c) }
    }

    pub fn save(&self) -> *mut c_void {
        let mut s = std::ptr::null_mut();
        // SAFETY: c is live; s receives the state.
        let r = unsafe { ffi::fmi2GetFMUstate(self.c, &mut s) };
        assert_eq!(r, 0, "{}", self.last_log());
        s
    }

    pub fn restore(&self, s: *mut c_void) {
        // SAFETY: s came from save on this instance.
        let r = unsafe { ffi::fmi2SetFMUstate(self.c, s) };
        assert_eq!(r, 0, "{}", self.last_log());
    }

    pub fn free_state(&self, mut s: *mut c_void) {
        // SAFETY: s came from save on this instance.
        let r = unsafe { ffi::fmi2FreeFMUstate(self.c, &mut s) };
        assert_eq!(r, 0);
    }
}

impl Drop for Fmu {
    fn drop(&mut self) {
        // SAFETY: c came from fmi2Instantiate and is freed once.
        unsafe { ffi::fmi2FreeInstance(self.c) };
    }
}

/// The variable names of the unpacked FMU's kind, in value-reference order, read back from its
/// modelDescription.xml (what an importer sees).
pub fn names_of(u: &Unpacked) -> Vec<String> {
    let xml = std::fs::read_to_string(u.dir.path().join("modelDescription.xml")).unwrap();
    xml.split("<ScalarVariable name=\"")
        .skip(1)
        .map(|s| s.split('"').next().unwrap().to_string())
        .collect()
}

pub const OK: c_int = Status::Ok as c_int;
pub const DISCARD: c_int = Status::Discard as c_int;
pub const ERROR: c_int = Status::Error as c_int;
