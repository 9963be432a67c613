//! `modelDescription.xml`: FMI 2.0 Co-Simulation, written from the variable table
//! ([`super::variables`]), with the units it names and the model structure (every output, and
//! every output again as an initial unknown, depending on everything).

use std::fmt::Write;

use super::variables::{Causality, Kind, UNITS, Variable};

/// The model identifier: the binary is `binaries/linux64/tvdsim_fmu.so`, its functions are the
/// plain `fmi2...` names.
pub const MODEL_IDENTIFIER: &str = "tvdsim_fmu";

/// The GUID of a model description's text (without the GUID): its CRC-32 and length in the
/// 8-4-4-4-12 form, so the same model always gets the same GUID and any change another one.
pub fn guid_of(text: &str) -> String {
    let crc = crc32fast::hash(text.as_bytes());
    let len = text.len() as u64;
    format!(
        "{{{crc:08x}-{:04x}-{:04x}-{:04x}-{:012x}}}",
        (len >> 48) & 0xffff,
        (len >> 32) & 0xffff,
        (len >> 16) & 0xffff,
        len & 0xffff_ffff_ffff
    )
}

fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// The description of a model named `model_name` with `variables` (value reference = index),
/// its default experiment from `start_s` to `stop_s` in steps of `step_s`, and its GUID.
pub fn model_description(
    model_name: &str,
    description: &str,
    variables: &[Variable],
    (start_s, stop_s, step_s): (f64, f64, f64),
) -> (String, String) {
    let body = body(
        model_name,
        description,
        variables,
        (start_s, stop_s, step_s),
    );
    let guid = guid_of(&body);
    (
        body.replacen("guid=\"\"", &format!("guid=\"{guid}\""), 1),
        guid,
    )
}

fn body(
    model_name: &str,
    description: &str,
    variables: &[Variable],
    (start_s, stop_s, step_s): (f64, f64, f64),
) -> String {
    let mut x = String::new();
    let version = env!("CARGO_PKG_VERSION");
    // `write!` into a String cannot fail.
    let _ = write!(
        x,
        "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n\
         <fmiModelDescription fmiVersion=\"2.0\" modelName=\"{}\" guid=\"\" description=\"{}\" \
         generationTool=\"tvdsim {version}\" variableNamingConvention=\"flat\" \
         numberOfEventIndicators=\"0\">\n",
        escape(model_name),
        escape(description),
    );
    let _ = writeln!(
        x,
        "  <CoSimulation modelIdentifier=\"{MODEL_IDENTIFIER}\" \
         canHandleVariableCommunicationStepSize=\"true\" canInterpolateInputs=\"false\" \
         canRunAsynchronuously=\"false\" canBeInstantiatedOnlyOncePerProcess=\"false\" \
         canNotUseMemoryManagementFunctions=\"true\" canGetAndSetFMUstate=\"true\" \
         canSerializeFMUstate=\"false\" providesDirectionalDerivative=\"false\"/>"
    );
    x.push_str("  <UnitDefinitions>\n");
    for (name, [kg, m, s, rad], factor) in UNITS {
        if !variables.iter().any(|v| v.unit == *name) {
            continue;
        }
        let mut base = String::new();
        for (n, e) in [("kg", kg), ("m", m), ("s", s), ("rad", rad)] {
            if *e != 0 {
                let _ = write!(base, " {n}=\"{e}\"");
            }
        }
        if *factor != 1.0 {
            let _ = write!(base, " factor=\"{factor:e}\"");
        }
        let _ = writeln!(
            x,
            "    <Unit name=\"{}\"><BaseUnit{base}/></Unit>",
            escape(name)
        );
    }
    x.push_str("  </UnitDefinitions>\n");
    let _ = writeln!(
        x,
        "  <DefaultExperiment startTime=\"{start_s}\" stopTime=\"{stop_s}\" stepSize=\"{step_s}\"/>"
    );
    x.push_str("  <ModelVariables>\n");
    for (vr, v) in variables.iter().enumerate() {
        let (causality, variability) = match (v.causality, v.kind) {
            (Causality::Parameter, _) => ("parameter", "fixed"),
            (Causality::Input, Kind::Real) => ("input", "continuous"),
            (Causality::Input, _) => ("input", "discrete"),
            (Causality::Output, Kind::Real) => ("output", "continuous"),
            (Causality::Output, _) => ("output", "discrete"),
        };
        let _ = writeln!(
            x,
            "    <!-- {} -->\n    <ScalarVariable name=\"{}\" valueReference=\"{vr}\" \
             causality=\"{causality}\" variability=\"{variability}\" description=\"{}\">",
            vr + 1,
            escape(&v.name),
            escape(&v.description)
        );
        let mut attrs = String::new();
        if let Some(start) = v.start {
            match v.kind {
                Kind::Real => {
                    let _ = write!(attrs, " start=\"{start}\"");
                }
                Kind::Integer => {
                    let _ = write!(attrs, " start=\"{}\"", start as i64);
                }
                Kind::Boolean => {
                    let _ = write!(attrs, " start=\"{}\"", start != 0.0);
                }
            }
        }
        if let Some((lo, hi)) = v.range {
            match v.kind {
                Kind::Integer => {
                    let _ = write!(attrs, " min=\"{}\" max=\"{}\"", lo as i64, hi as i64);
                }
                _ => {
                    let _ = write!(attrs, " min=\"{lo}\" max=\"{hi}\"");
                }
            }
        }
        if !v.unit.is_empty() && v.kind == Kind::Real {
            let _ = write!(attrs, " unit=\"{}\"", escape(v.unit));
        }
        let tag = match v.kind {
            Kind::Real => "Real",
            Kind::Integer => "Integer",
            Kind::Boolean => "Boolean",
        };
        let _ = writeln!(x, "      <{tag}{attrs}/>\n    </ScalarVariable>");
    }
    x.push_str("  </ModelVariables>\n  <ModelStructure>\n    <Outputs>\n");
    let outputs: Vec<usize> = (0..variables.len())
        .filter(|&i| variables[i].causality == Causality::Output)
        .collect();
    for i in &outputs {
        let _ = writeln!(x, "      <Unknown index=\"{}\"/>", i + 1);
    }
    x.push_str("    </Outputs>\n    <InitialUnknowns>\n");
    for i in &outputs {
        let _ = writeln!(x, "      <Unknown index=\"{}\"/>", i + 1);
    }
    x.push_str("    </InitialUnknowns>\n  </ModelStructure>\n</fmiModelDescription>\n");
    x
}
