//! The seven brakes chosen at run time: their infos and modelDescriptions.

use super::*;
use ewb_models::brake::ModelVisitor;
use fmi_export::fmi3::description::Terminal;

/// The FMU's info for a model chosen at run time.
pub fn info(id: ModelId) -> FmuInfo {
    struct InfoOf;
    impl ModelVisitor for InfoOf {
        type Output = FmuInfo;
        fn visit<M: Model>(self) -> FmuInfo {
            fmi_export::model::info_of::<BrakeFmu<M>>()
        }
    }
    id.visit(InfoOf)
}

/// The FMU's info with its ModelStructure (outputs', derivatives' and initial unknowns'
/// dependencies), for the modelDescription.
pub fn described_info(id: ModelId) -> FmuInfo {
    let sensitivity = structure::Sensitivity::of(id);
    let mut info = info(id);
    let (outputs, derivatives) = structure::continuous(&info, &sensitivity);
    info.output_dependencies = outputs;
    info.derivative_dependencies = derivatives;
    info.initial_dependencies = structure::initial(&info, &sensitivity)
        .into_iter()
        .map(|(vr, deps)| (vr, Some(deps)))
        .collect();
    info
}

/// The modelDescription.xml of a model's FMU.
pub fn model_description(id: ModelId) -> String {
    fmi_export::fmi2::description::model_description(&described_info(id))
}

/// The FMI 3.0 modelDescription.xml of a model's FMU.
pub fn model_description3(id: ModelId) -> String {
    fmi_export::fmi3::description::model_description(&described_info(id))
}

/// The brake's terminal for the vehicle (the vehicle FMU has the matching one): the request
/// in, the torque out.
pub fn vehicle_terminal() -> Terminal {
    Terminal {
        name: "vehicle",
        kind: BRAKE_VEHICLE_TERMINAL,
        description: "To the vehicle: the requested clamping force F_req in (control = force), \
                      the brake torque T_b out",
        members: vec![("F_req", "F_req"), ("T_b", "T_b")],
    }
}

/// The terminalKind that a brake's and a vehicle's terminals share.
pub const BRAKE_VEHICLE_TERMINAL: &str = "ewb.BrakeVehicle";

/// terminalsAndIcons.xml of a model's FMI 3.0 FMU.
pub fn terminals_and_icons(id: ModelId) -> Result<String, String> {
    fmi_export::fmi3::description::terminals_and_icons(&info(id), &[vehicle_terminal()])
        .map_err(|e| e.to_string())
}

/// The number of variables all seven FMUs share (the state derivatives of Model Exchange
/// follow them, one per state of the model, then the variables of FMI 3.0 only).
pub fn common_variables() -> usize {
    info(ModelId::Benchmark)
        .variables
        .iter()
        .take_while(|v| v.causality != Causality::Local && !v.fmi3_only)
        .count()
}
