//! The variables the glue uses, found by name in the table once, and the design they give.

use super::*;
use ewb_models::shared::{Registry, Shared};

/// What a variable of the table is to the model.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) enum Role {
    /// Row `row` of the model's output (in `OUTPUTS`), times n_faces mu r_eff for T_b.
    Output { row: usize, torque: bool },
    /// The time derivative of the model's state `k`.
    Derivative(usize),
    /// The voltage the motor sees.
    Drive,
    /// The requested clamping force (force-request mode).
    Request,
    /// FMI 3.0's event indicator of the contact switch.
    Indicator,
    /// A parameter or the input: a value, not a model quantity.
    Value,
}

/// The variables the glue uses, found by name in the table.
#[derive(Clone, Debug)]
pub(super) struct Layout {
    pub(super) v_m: RealVariable,
    pub(super) f_req: RealVariable,
    pub(super) control: IntegerVariable,
    pub(super) force_control: BooleanVariable,
    /// The ECU's settings, in the order of `GAINS`.
    pub(super) gains: Vec<RealVariable>,
    pub(super) parameters: Vec<RealVariable>,
    pub(super) r_eff: RealVariable,
    pub(super) n_faces: IntegerVariable,
    pub(super) actuation: IntegerVariable,
    pub(super) contact: IntegerVariable,
    pub(super) x_gap: RealVariable,
    pub(super) v_max: RealVariable,
    /// The step size the importer declared (0: none).
    pub(super) prepared_step_size: RealVariable,
    /// The model's states, in its order.
    pub(super) states: Vec<RealVariable>,
    /// The role of each variable, by value reference.
    pub(super) roles: Vec<Role>,
}

/// The layouts in use, by model and table (FMI 3.0's has variables of its own): one per
/// library and FMI version, whatever the number of instances.
static LAYOUTS: Registry<(&'static str, usize), Layout> = Registry::new();

pub(super) type SharedLayout = Shared<(&'static str, usize), Layout>;

impl Layout {
    /// The layout of model M's table `info`: the one in use, or found now.
    pub(super) fn shared<M: Model>(info: &FmuInfo) -> ModelResult<SharedLayout> {
        LAYOUTS.share((info.model_identifier, info.variables.len()), || {
            Layout::of::<M>(info)
        })
    }

    pub(super) fn of<M: Model>(info: &FmuInfo) -> ModelResult<Layout> {
        let states = M::STATES
            .iter()
            .map(|s| info.real(s))
            .collect::<Result<Vec<_>, _>>()?;
        let roles = info
            .variables
            .iter()
            .map(|v| match (v.causality, v.derivative) {
                (Causality::Output, _) if v.name == "V_drive" => Role::Drive,
                (Causality::Input, _) if v.name == "F_req" => Role::Request,
                (Causality::Output, _) => Role::Output {
                    row: table::output_index(v.name),
                    torque: v.name == "T_b",
                },
                (Causality::Local, None) if v.name == table::CONTACT_INDICATOR => Role::Indicator,
                (Causality::Local, Some(of)) => states
                    .iter()
                    .position(|s| s.vr() == of)
                    .map_or(Role::Value, Role::Derivative),
                _ => Role::Value,
            })
            .collect();
        Ok(Layout {
            v_m: info.real("V_m")?,
            f_req: info.real("F_req")?,
            control: info.integer("control")?,
            force_control: info.boolean("force_control")?,
            gains: GAINS
                .iter()
                .map(|g| info.real(g.name))
                .collect::<Result<_, _>>()?,
            parameters: REAL_PARAMETERS
                .iter()
                .map(|rp| info.real(rp.name))
                .collect::<Result<_, _>>()?,
            r_eff: info.real("r_eff")?,
            n_faces: info.integer("n_faces")?,
            actuation: info.integer("actuation")?,
            contact: info.integer("contact")?,
            x_gap: info.real("x_gap")?,
            v_max: info.real("V_max")?,
            prepared_step_size: info.real(table::PREPARED_STEP_SIZE)?,
            states,
            roles,
        })
    }

    pub(super) fn law(&self, values: &Values) -> ContactLaw {
        table::contact_of(values.integer(self.contact))
    }

    /// Force-request mode when control = force, which force_control = true sets (for
    /// importers that cannot set the Enumeration; `BrakeFmu::implied` keeps the two alike,
    /// and the design's check refuses them apart).
    pub(super) fn control(&self, values: &Values) -> Control {
        table::control_of(values.integer(self.control))
    }

    /// Whether control and force_control disagree (a blob written apart from the sets).
    pub(super) fn control_conflict(&self, values: &Values) -> Option<String> {
        let (control, flag) = (
            values.integer(self.control),
            values.boolean(self.force_control),
        );
        (flag != (self.control(values) == Control::Force)).then(|| {
            format!(
                "control = {control} and force_control = {flag} are not allowed together: \
                 force_control = true is control = force (2), false is control = voltage (1)"
            )
        })
    }

    /// The ECU's settings from the values of their variables.
    pub(super) fn gains(&self, values: &Values) -> Gains {
        let mut g = Gains::default();
        for (gain, &v) in GAINS.iter().zip(&self.gains) {
            (gain.set)(&mut g, values.real(v));
        }
        g
    }

    /// The ECU of force-request mode (none in voltage mode), holding 0 V until it starts.
    pub(super) fn ecu(&self, values: &Values, p: &Parameters) -> Option<Ecu> {
        let c = p.coefficients();
        let theta_rest = -values.real(self.x_gap) / (c.a3 * c.a4);
        (self.control(values) == Control::Force)
            .then(|| Ecu::new(self.gains(values), theta_rest, values.real(self.v_max)))
    }

    /// The start state: the lifted rest state x_gap off the disc
    /// ([`rest_state`](ewb_models::design::rest_state)), or the states' start values.
    pub(super) fn start_state(&self, names: &[&str], values: &Values, p: &Parameters) -> Vec<f64> {
        let x_gap = values.real(self.x_gap);
        if x_gap == 0.0 {
            return self.states.iter().map(|&s| values.real(s)).collect();
        }
        ewb_models::design::rest_state(p, x_gap, names)
    }

    /// The whole design from the values of the parameter variables.
    pub(super) fn design(&self, values: &Values) -> Design {
        Design {
            parameters: self.parameters(values),
            r_eff: values.real(self.r_eff),
            n_faces: values.integer(self.n_faces),
            contact: self.law(values),
            x_gap: values.real(self.x_gap),
            v_max: values.real(self.v_max),
            control: self.control(values),
            gains: self.gains(values),
        }
    }

    /// The design from the values of the parameter variables.
    pub(super) fn parameters(&self, values: &Values) -> Parameters {
        let mut p = Parameters::default();
        for (rp, &v) in REAL_PARAMETERS.iter().zip(&self.parameters) {
            (rp.set)(&mut p, values.real(v));
        }
        p.actuation = table::actuation_of(values.integer(self.actuation));
        p
    }

    /// Prepares the step size the importer declared (`prepared_step_size`; none if 0).
    pub(super) fn prepare_declared(
        &self,
        stepper: &mut HybridStepper,
        values: &Values,
    ) -> Result<(), String> {
        let h = values.real(self.prepared_step_size);
        if h > 0.0 {
            stepper.prepare_step_size(h).map_err(|e| {
                format!(
                    "{} = {h:?} s cannot be prepared: {e}",
                    table::PREPARED_STEP_SIZE
                )
            })?;
        }
        Ok(())
    }

    /// n_faces * mu * r_eff [m]: T_b per unit F_c.
    pub(super) fn torque_per_force(&self, values: &Values, p: &Parameters) -> f64 {
        f64::from(values.integer(self.n_faces)) * p.mu * values.real(self.r_eff)
    }
}
