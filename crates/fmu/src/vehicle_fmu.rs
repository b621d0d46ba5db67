//! The QuarterVehicle FMU (Co-Simulation): the quarter vehicle of `ewb_models::vehicle` and
//! the driver's brake request, served by the same generic FMI layer as the brakes. Coupled
//! with any brake FMU in force-request mode (its F_req to the brake's F_req, the brake's
//! T_b to its T_b) it is the braking manoeuvre of scripts/braking.py, for co-simulation
//! engines and system descriptions (scripts/systems/).

use crate::setting_variables::{parameter, real};
use ewb_models::vehicle::{MANOEUVRE, Manoeuvre, QuarterVehicle};
use fmi_export::model::{Model, ModelError, ModelResult};
use fmi_export::state::Interface;
use fmi_export::values::{BooleanVariable, InputRates, RealVariable, Values};
use fmi_export::variables::{
    Capabilities, Causality, FmuInfo, Initial, Kind, Unit, Value, ValueReference, Variability,
    Variable, stable_guid,
};

/// The outputs: name, unit, description.
const OUTPUTS: [(&str, &str, &str); 7] = [
    ("v", "m/s", "Vehicle speed"),
    ("omega_wheel", "rad/s", "Wheel speed"),
    ("slip", "1", "Wheel slip (v - omega_wheel R_w)/v"),
    ("distance", "m", "Distance travelled since the start"),
    ("F_x", "N", "Longitudinal tyre force (decelerating)"),
    (
        "F_req",
        "N",
        "The driver's brake request: a ramp to F_peak from t_brake over t_rise",
    ),
    (
        "t_stop",
        "s",
        "When the vehicle stopped (time since the start; 0 while it moves)",
    ),
];

fn table() -> Vec<Variable> {
    let mut v = vec![
        Variable::input("T_b", real("N.m", Some(0.0), None), Value::Real(0.0))
            .described("Brake torque (a magnitude >= 0, against the wheel's rotation)"),
    ];
    for (name, unit, description) in OUTPUTS {
        v.push(Variable::output(name, real(unit, None, None)).described(description));
    }
    v.push(
        Variable::output("stopped", Kind::Boolean)
            .with_variability(Variability::Discrete)
            .described("Whether the vehicle has come to a stop (v reached v_stop)"),
    );
    let defaults = Manoeuvre::default();
    for setting in &MANOEUVRE {
        v.push(parameter(setting, &defaults));
    }
    // FMI 3.0 only, after everything FMI 2.0 has.
    v.push(Variable::time("s"));
    v
}

/// The variables the glue uses, found by name.
#[derive(Clone, Debug)]
struct Layout {
    torque: RealVariable,
    stopped: BooleanVariable,
    parameters: Vec<RealVariable>,
    outputs: Vec<ValueReference>,
}

impl Layout {
    fn of(info: &FmuInfo) -> ModelResult<Layout> {
        Ok(Layout {
            torque: info.real("T_b")?,
            stopped: info.boolean("stopped")?,
            parameters: MANOEUVRE
                .iter()
                .map(|s| info.real(s.name))
                .collect::<Result<_, _>>()?,
            outputs: OUTPUTS
                .iter()
                .map(|o| info.real(o.0).map(RealVariable::vr))
                .collect::<Result<_, _>>()?,
        })
    }

    /// The manoeuvre the parameters in `values` set.
    fn manoeuvre(&self, values: &Values) -> Manoeuvre {
        let mut m = Manoeuvre::default();
        for (setting, &vr) in MANOEUVRE.iter().zip(&self.parameters) {
            (setting.set)(&mut m, values.real(vr));
        }
        m
    }
}

/// The quarter vehicle as an FMI 2.0 Co-Simulation model.
#[derive(Clone, Debug)]
pub struct VehicleFmu {
    vehicle: QuarterVehicle,
    manoeuvre: Manoeuvre,
    /// The start time (the vehicle counts time from it).
    start: f64,
    layout: std::sync::Arc<Layout>,
}

impl VehicleFmu {
    fn time(&self) -> f64 {
        self.start + self.vehicle.elapsed()
    }
}

impl Model for VehicleFmu {
    fn info() -> FmuInfo {
        let version = env!("CARGO_PKG_VERSION");
        let variables = table();
        let mut info = FmuInfo::builder("QuarterVehicle", version, *b"EWBQVEH\0")
            .description(
                "A quarter vehicle braking on one wheel: Burckhardt tyre, wheel lock and \
                 standstill, and the driver's brake request",
            )
            .guid(stable_guid(&format!("ewb:QuarterVehicle:{version}")))
            .capabilities(Capabilities {
                can_get_and_set_fmu_state: true,
                can_serialize_fmu_state: true,
                can_handle_variable_communication_step_size: true,
                ..Capabilities::default()
            })
            .generation_tool(format!("ewb {version}"))
            .variables(variables)
            .units(units())
            .log_categories(&fmi_export::instance::LOG_CATEGORIES)
            .default_experiment(0.0, 10.0, 1e-3)
            .build();
        // No output depends on T_b directly (it acts through the step); all are computed,
        // at initialization from the parameters alone: the vehicle rolls freely at v0 (or
        // stands, at or below v_stop), the request is its ramp at the start time.
        let outputs = info.with_causality(Causality::Output);
        info.output_dependencies = outputs.iter().map(|&vr| (vr, vec![])).collect();
        let rolling: &[&str] = &["v0", "R_w", "v_stop"];
        let initial = |name: &str| -> Vec<&str> {
            match name {
                "v" => vec!["v0", "v_stop"],
                "omega_wheel" | "slip" => rolling.to_vec(),
                "F_x" => [rolling, &["m", "c1", "c2", "c3"]].concat(),
                "F_req" => vec!["F_peak", "t_brake", "t_rise"],
                // distance 0, t_stop 0 (a stop at the start is at time 0), stopped.
                "stopped" => vec!["v0", "v_stop"],
                _ => vec![],
            }
        };
        info.initial_dependencies = outputs
            .iter()
            .filter(|vr| info.variables[vr.index()].initial != Some(Initial::Exact))
            .map(|&vr| {
                let mut deps: Vec<ValueReference> = initial(info.variables[vr.index()].name)
                    .into_iter()
                    .filter_map(|n| info.value_reference(n))
                    .collect();
                deps.sort();
                (vr, Some(deps))
            })
            .collect();
        info
    }

    fn check(info: &FmuInfo, values: &Values) -> ModelResult<Vec<String>> {
        let layout = Layout::of(info)?;
        // The layer has checked each against min and max; the same rule, named.
        for (setting, &v) in MANOEUVRE.iter().zip(&layout.parameters) {
            setting.check(values.real(v))?;
        }
        // Burckhardt's curve brakes at every slip: mu(s) >= 0 on [0, 1] holds where it
        // does at lock-up (mu is concave), else a locked wheel would push the car.
        let tyre = layout.manoeuvre(values).vehicle.tyre;
        let (c1, c2, c3) = (tyre.c1, tyre.c2, tyre.c3);
        let locked = ewb_models::vehicle::Tyre { c1, c2, c3: 0.0 }.friction(1.0);
        if c3 > locked {
            return Err(format!(
                "c3 = {c3:?} is not allowed with c1 = {c1:?} and c2 = {c2:?}: the friction at \
                 lock-up, c1 (1 - exp(-c2)) - c3, would be negative (a locked wheel would push \
                 the car); c3 must be <= {locked:?}"
            )
            .into());
        }
        Ok(vec![])
    }

    fn new(info: &FmuInfo, values: &Values) -> ModelResult<Self> {
        let layout = Layout::of(info)?;
        let manoeuvre = layout.manoeuvre(values);
        Ok(VehicleFmu {
            vehicle: QuarterVehicle::new(manoeuvre.vehicle, manoeuvre.v0),
            manoeuvre,
            start: 0.0,
            layout: std::sync::Arc::new(layout),
        })
    }

    fn start(&mut self, _: &Values, time: f64) -> ModelResult<()> {
        self.start = time;
        Ok(())
    }

    fn do_step(&mut self, values: &Values, _: &InputRates, _: f64, h: f64) -> ModelResult<()> {
        self.vehicle
            .advance(values.real(self.layout.torque), h)
            .map_err(|e| ModelError::Refused(e.to_string()))
    }

    fn output(&self, vr: ValueReference, _: &Values) -> f64 {
        let car = &self.vehicle;
        match self.layout.outputs.iter().position(|&o| o == vr) {
            Some(0) => car.speed(),
            Some(1) => car.wheel_speed(),
            Some(2) => car.slip(),
            Some(3) => car.distance(),
            Some(4) => car.tyre_force(),
            Some(5) => self.manoeuvre.request(self.time()),
            Some(6) => car.stopped_after().unwrap_or(0.0),
            // The layer asks only for the Real outputs above.
            _ => f64::NAN,
        }
    }

    fn save(&self) -> Vec<f64> {
        let mut saved = vec![self.start];
        saved.extend(self.vehicle.save());
        saved
    }

    fn restore(
        info: &FmuInfo,
        values: &Values,
        saved: &[f64],
        _: Interface,
        _: f64,
    ) -> ModelResult<Self> {
        let mut model = Self::new(info, values)?;
        let (&start, rest) = saved
            .split_first()
            .ok_or("a saved vehicle state holds its start time first")?;
        if !start.is_finite() {
            return Err(format!("the saved start time {start} is not finite").into());
        }
        model.start = start;
        model.vehicle.restore(rest)?;
        Ok(model)
    }

    fn discrete_outputs(&self, _: &Values) -> Vec<(ValueReference, Value)> {
        vec![(
            self.layout.stopped.vr(),
            Value::Boolean(self.vehicle.stopped_after().is_some()),
        )]
    }
}

fn units() -> Vec<Unit> {
    let u = |name, base| Unit {
        name,
        base,
        display: vec![],
    };
    vec![
        u("N.m", [1, 2, -2, 0, 0, 0, 0, 0]),
        u("N", [1, 1, -2, 0, 0, 0, 0, 0]),
        u("m", [0, 1, 0, 0, 0, 0, 0, 0]),
        u("m/s", [0, 1, -1, 0, 0, 0, 0, 0]),
        u("rad/s", [0, 0, -1, 0, 0, 0, 0, 1]),
        u("s", [0, 0, 1, 0, 0, 0, 0, 0]),
        u("kg", [1, 0, 0, 0, 0, 0, 0, 0]),
        u("kg.m2", [1, 2, 0, 0, 0, 0, 0, 0]),
        u("1", [0, 0, 0, 0, 0, 0, 0, 0]),
    ]
}

/// The modelDescription.xml of the QuarterVehicle FMU.
pub fn model_description() -> String {
    fmi_export::fmi2::description::model_description(&fmi_export::model::info_of::<VehicleFmu>())
}

/// The FMI 3.0 modelDescription.xml of the QuarterVehicle FMU.
pub fn model_description3() -> String {
    fmi_export::fmi3::description::model_description(&fmi_export::model::info_of::<VehicleFmu>())
}

/// terminalsAndIcons.xml of the QuarterVehicle FMI 3.0 FMU: the terminal that matches the
/// brakes' (the request out, the torque in).
pub fn terminals_and_icons() -> Result<String, String> {
    let terminal = fmi_export::fmi3::description::Terminal {
        name: "brake",
        kind: crate::brake_fmu::BRAKE_VEHICLE_TERMINAL,
        description: "To the brake: the driver's request F_req out, the brake torque T_b in",
        members: vec![("F_req", "F_req"), ("T_b", "T_b")],
    };
    fmi_export::fmi3::description::terminals_and_icons(
        &fmi_export::model::info_of::<VehicleFmu>(),
        &[terminal],
    )
    .map_err(|e| e.to_string())
}
