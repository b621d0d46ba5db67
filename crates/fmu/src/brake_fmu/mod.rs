//! The EWB models as FMI models: the one table of variables that all seven FMUs share
//! (`table`), and the glue between it and a model. The FMI layer (crate `fmi-export`) knows
//! nothing of brakes; the models (crate `ewb-models`) know nothing of FMI; this module is
//! where they meet. Variables are found in the table by name, once, when a model is built.

mod describe;
mod layout;
mod model_exchange;
mod saved;
mod shared_design;
mod structure;
mod table;

pub use describe::{
    BRAKE_VEHICLE_TERMINAL, common_variables, described_info, info, model_description,
    model_description3, terminals_and_icons, vehicle_terminal,
};
use layout::{Layout, Role, SharedLayout};
pub use shared_design::designs_in_use;
use shared_design::{SharedDesign, shared_design};

pub use table::{ACTUATIONS, CONTACTS, CONTROLS, Control, DEFAULT_R_EFF, DEFAULT_V_MAX};

use ewb_models::brake::parameters::{Pads, Parameters, REAL_PARAMETERS};
use ewb_models::brake::{Model, ModelId, StateSpace};
use ewb_models::design::Design;
use ewb_models::ecu::{Ecu, EcuError, GAINS, Gains, Reading};
use ewb_models::hybrid::{ContactLaw, HybridStepper, drive};
use fmi_export::model::{
    DiscreteUpdate, Model as FmuModel, ModelError, ModelExchange, ModelExchangeCalls, ModelResult,
};
use fmi_export::state::Interface;
use fmi_export::values::{BooleanVariable, InputRates, IntegerVariable, RealVariable, Values};
use fmi_export::variables::{Capabilities, Causality, FmuInfo, Value, ValueReference, stable_guid};
use std::marker::PhantomData;

/// An EWB model served as an FMU's model, for FMI 2.0 and FMI 3.0 alike (Co-Simulation and
/// Model Exchange).
pub struct BrakeFmu<M: Model> {
    /// Co-Simulation: the model stepped exactly, across lift-off and re-contact.
    stepper: HybridStepper,
    /// What every instance of this design shares: the stepper at rest, and for Model
    /// Exchange the model in its own coordinates with the pads in contact and lifted.
    design: SharedDesign,
    /// Model Exchange: which contact mode holds (switched in Event Mode).
    pads: Pads,
    law: ContactLaw,
    /// The supply limit [V].
    v_max: f64,
    /// Whether the instance has warned that V_m exceeds the supply limit (once).
    warned: bool,
    layout: SharedLayout,
    /// n_faces * mu * r_eff [m]
    torque_per_force: f64,
    /// Force-request mode: the brake ECU that drives the motor.
    ecu: Option<Ecu>,
    /// Model Exchange: what the last event noticed (instants whose time events the
    /// importer passed), said at the next note.
    note: Option<String>,
    model: PhantomData<M>,
}

// Not derived: that would ask M (a marker type) to be Clone.
impl<M: Model> Clone for BrakeFmu<M> {
    fn clone(&self) -> Self {
        BrakeFmu {
            stepper: self.stepper.clone(),
            design: self.design.clone(),
            pads: self.pads,
            law: self.law,
            v_max: self.v_max,
            warned: self.warned,
            layout: self.layout.clone(),
            torque_per_force: self.torque_per_force,
            ecu: self.ecu.clone(),
            note: self.note.clone(),
            model: PhantomData,
        }
    }
}

impl<M: Model> BrakeFmu<M> {
    /// The model output row of an output variable, and the factor that turns it into the
    /// variable (T_b is n_faces mu r_eff F_c).
    fn output_row(&self, vr: ValueReference) -> (usize, f64) {
        match self.layout.roles.get(vr.index()) {
            Some(&Role::Output { row, torque }) => {
                (row, if torque { self.torque_per_force } else { 1.0 })
            }
            // Not an output: the layer asks only for outputs, so this is never reached.
            _ => (0, f64::NAN),
        }
    }

    /// A row of the model's matrices times the continuous states in `values`.
    fn times_states(&self, row: impl Iterator<Item = f64>, values: &Values) -> f64 {
        row.zip(&self.layout.states)
            .map(|(a, &s)| a * values.real(s))
            .sum()
    }

    /// The voltage the motor sees for the input in `values`, and d(V_drive)/d(V_m): 1 up to
    /// the supply limit, which is the paper's own 12 V input (the limit is inclusive), and 0
    /// beyond it. In force-request mode the ECU's held voltage, on which no input acts
    /// directly.
    fn drive(&self, values: &Values) -> (f64, f64) {
        if let Some(ecu) = &self.ecu {
            return (ecu.held(), 0.0);
        }
        let v_m = values.real(self.layout.v_m);
        (
            drive(v_m, self.v_max),
            f64::from(u8::from(v_m.abs() <= self.v_max)),
        )
    }

    /// The voltage input of the stepper: V_m (which it clamps), or the ECU's held voltage.
    fn stepper_input(&self, values: &Values) -> f64 {
        self.ecu
            .as_ref()
            .map_or_else(|| values.real(self.layout.v_m), Ecu::held)
    }

    /// The input's rate as the stepper sees it (the held voltage does not change).
    fn stepper_rate(&self, rates: &InputRates) -> f64 {
        if self.ecu.is_some() {
            0.0
        } else {
            rates.rate(self.layout.v_m)
        }
    }
}

/// How far beyond the supply limit (relative) V_m must be for the warning.
const SATURATION_NOTICE: f64 = 1e-9;

/// The row of X_w in the model outputs.
const TRAVEL: usize = 1;

/// Model Exchange: how far below the disc X_w must be for the pads to lift [m], 1e-12 of
/// X_w's nominal (1 mm): far below any physical effect (K_cal times it is some 1e-8 N),
/// far above a solver's rounding of a state at rest on the disc.
pub const CONTACT_BAND: f64 = 1e-15;

impl<M: Model> FmuModel for BrakeFmu<M> {
    const MODEL_EXCHANGE: Option<ModelExchangeCalls<Self>> = Some(ModelExchangeCalls::of());

    fn info() -> FmuInfo {
        let id = M::ID;
        let version = env!("CARGO_PKG_VERSION");
        let variables = table::variables::<M>();
        let mut info = FmuInfo::builder(id.name(), version, *b"EWBFMUS\0")
            .description(id.description())
            .guid(stable_guid(&format!("ewb:{}:{version}", id.name())))
            .capabilities(Capabilities {
                can_get_and_set_fmu_state: true,
                can_serialize_fmu_state: true,
                provides_directional_derivative: true,
                can_interpolate_inputs: true,
                max_output_derivative_order: 1,
                can_handle_variable_communication_step_size: true,
            })
            .generation_tool(format!("ewb {version}"))
            .variables(variables)
            .units(table::units())
            .enumerations(vec![
                table::actuation_type(),
                table::contact_type(),
                table::control_type(),
            ])
            .log_categories(&fmi_export::instance::LOG_CATEGORIES)
            .default_experiment(0.0, 2.0, 1e-3)
            // X_w (theta_m in ROMs 5, 6): where the pads touch the disc.
            .event_indicators(1)
            .build();
        info.states = M::STATES
            .iter()
            .filter_map(|s| info.value_reference(s))
            .collect();
        // ModelStructure is left to `described_info`: the instances never read it, and it
        // costs some thirty state-space builds (fmi2Instantiate asks for the info).
        info
    }

    fn check(info: &FmuInfo, values: &Values) -> ModelResult<Vec<String>> {
        let layout = Layout::shared::<M>(info)?;
        if let Some(conflict) = layout.control_conflict(values) {
            return Err(conflict.into());
        }
        let warnings = layout.design(values).validate(M::ID)?;
        Ok(warnings
            .iter()
            .map(std::string::ToString::to_string)
            .collect())
    }

    /// control = force (2) is force_control = true, and control = voltage (1) false: one
    /// setting, seen as an Enumeration and as a Boolean.
    fn implied(
        info: &FmuInfo,
        vr: ValueReference,
        value: &Value,
    ) -> Option<(ValueReference, Value)> {
        // By name, not the whole layout: this is asked of every parameter set.
        let (control, flag) = (
            info.value_reference("control")?,
            info.value_reference("force_control")?,
        );
        let force = table::control_value(Control::Force);
        match *value {
            Value::Integer(c) if vr == control => Some((flag, Value::Boolean(c == force))),
            Value::Boolean(on) if vr == flag => {
                let mode = if on { Control::Force } else { Control::Voltage };
                Some((control, Value::Integer(table::control_value(mode))))
            }
            _ => None,
        }
    }

    fn check_start(info: &FmuInfo, values: &Values) -> ModelResult<()> {
        let layout = Layout::shared::<M>(info)?;
        let x_gap = values.real(layout.x_gap);
        if x_gap > 0.0 {
            // One rule for the start: the clearance defines it, or the start values do.
            if let Some((name, value)) = M::STATES
                .iter()
                .zip(&layout.states)
                .map(|(n, &s)| (n, values.real(s)))
                .find(|(_, v)| *v != 0.0)
            {
                return Err(format!(
                    "x_gap = {x_gap:?} m and the start value {name} = {value:?} are not allowed \
                     together: with a clearance the brake starts at rest x_gap off the disc; set \
                     either x_gap or the start values"
                )
                .into());
            }
        }
        Ok(())
    }

    fn new(info: &FmuInfo, values: &Values) -> ModelResult<Self> {
        let layout = Layout::shared::<M>(info)?;
        let p = layout.parameters(values);
        M::validate(&p).map_err(|e| e.to_string())?;
        let (law, v_max) = (layout.law(values), values.real(layout.v_max));
        let design = shared_design::<M>(&p, law, v_max).map_err(|e| e.to_string())?;
        let mut stepper = design.stepper.clone();
        // The start: the clearance, or the states' start values (0 unless set).
        let x0 = layout.start_state(M::STATES, values, &p);
        if x0.iter().any(|&x| x != 0.0) {
            stepper.set_state(&x0);
        }
        // A declared step size is prepared now (its matrices shared with the other
        // instances of the design that declared it).
        layout.prepare_declared(&mut stepper, values)?;
        Ok(BrakeFmu {
            pads: stepper.pads(),
            stepper,
            design,
            law,
            v_max,
            warned: false,
            torque_per_force: layout.torque_per_force(values, &p),
            ecu: layout.ecu(values, &p),
            note: None,
            layout,
            model: PhantomData,
        })
    }

    fn do_step(&mut self, values: &Values, rates: &InputRates, t: f64, h: f64) -> ModelResult<()> {
        self.advance(values, rates, t, h, false).map(|_| ())
    }

    fn step_to_event(
        &mut self,
        values: &Values,
        rates: &InputRates,
        t: f64,
        h: f64,
    ) -> ModelResult<f64> {
        self.advance(values, rates, t, h, true)
    }

    /// The ECU's instant, if one is due at `time` (a step returned early at it); the pads
    /// have switched within the step that met the switch.
    fn update_at_event(&mut self, values: &Values, time: f64) -> ModelResult<Option<f64>> {
        let Some(ecu) = &mut self.ecu else {
            return Ok(None);
        };
        let f_req = values.real(self.layout.f_req);
        if !ecu.rerun_start(time, &self.stepper, f_req) {
            let reading = Reading::of(&self.stepper, ecu.held(), f_req);
            ecu.sample_due(time, reading);
        }
        Ok(Some(ecu.next_instant()))
    }

    fn output(&self, vr: ValueReference, values: &Values) -> f64 {
        match self.layout.roles.get(vr.index()) {
            Some(Role::Drive) => return self.drive(values).0,
            Some(Role::Indicator) => {
                return match self.law {
                    ContactLaw::Linear => -1.0,
                    ContactLaw::Unilateral => -self.stepper.output(TRAVEL, 0.0),
                };
            }
            _ => {}
        }
        let (row, factor) = self.output_row(vr);
        self.physical(
            row,
            factor * self.stepper.output(row, self.stepper_input(values)),
        )
    }

    fn output_derivative(&self, vr: ValueReference, values: &Values, rates: &InputRates) -> f64 {
        if self.layout.roles.get(vr.index()) == Some(&Role::Drive) {
            // d(V_drive)/dt: the input's rate within the limit, 0 beyond it and when held.
            return self.drive(values).1 * rates.rate(self.layout.v_m);
        }
        let (row, factor) = self.output_row(vr);
        factor
            * self.stepper.output_derivative(
                row,
                self.stepper_input(values),
                self.stepper_rate(rates),
            )
    }

    fn partial_derivative(
        &self,
        output: ValueReference,
        input: ValueReference,
        values: &Values,
    ) -> f64 {
        // F_req acts only at the ECU's instants, never directly.
        if self.layout.roles.get(input.index()) == Some(&Role::Request) {
            return 0.0;
        }
        // Beyond the supply limit, and in force-request mode, nothing depends on V_m.
        let slope = self.drive(values).1;
        if self.layout.roles.get(output.index()) == Some(&Role::Drive) {
            return slope;
        }
        let (row, factor) = self.output_row(output);
        factor * self.stepper.stepper().model().d[row] * slope
    }

    fn retune(&mut self, info: &FmuInfo, values: &Values) -> ModelResult<()> {
        let p = self.layout.parameters(values);
        M::validate(&p).map_err(|e| e.to_string())?;
        debug_assert_eq!(info.variables.len(), self.layout.roles.len());
        let design =
            shared_design::<M>(&p, self.stepper.law(), self.v_max).map_err(|e| e.to_string())?;
        let mut stepper = self.stepper.clone();
        stepper.continue_in(design.stepper.clone());
        // As `new` does; a size that cannot be prepared is then discretised at its step.
        self.layout.prepare_declared(&mut stepper, values).ok();
        self.stepper = stepper;
        self.design = design;
        self.torque_per_force = self.layout.torque_per_force(values, &p);
        Ok(())
    }

    /// The mode (contact 0, lifted 1) for Model Exchange, the ECU's state (four zeros in
    /// voltage mode), then the stepper's exact state and mode.
    fn save(&self) -> Vec<f64> {
        self.saved()
    }

    fn restore(
        info: &FmuInfo,
        values: &Values,
        saved: &[f64],
        interface: Interface,
        time: f64,
    ) -> ModelResult<Self> {
        Self::new(info, values)?.restored(saved, interface, time)
    }

    fn start(&mut self, values: &Values, time: f64) -> ModelResult<()> {
        if let Some(ecu) = &mut self.ecu {
            ecu.check_start(time)?;
            let f_req = values.real(self.layout.f_req);
            ecu.start(time, Reading::of(&self.stepper, ecu.held(), f_req));
        }
        Ok(())
    }

    fn initial_values(&self, _: &Values) -> Vec<(ValueReference, Value)> {
        // The states as the stepper starts from them (the clearance, or the start values).
        self.layout
            .states
            .iter()
            .zip(self.stepper.state())
            .map(|(s, x)| (s.vr(), Value::Real(x)))
            .collect()
    }

    fn note(&mut self, values: &Values) -> Option<String> {
        if self.ecu.is_some() {
            return self.note.take();
        }
        if self.warned {
            return None;
        }
        let v_m = values.real(self.layout.v_m);
        // Beyond a rounding of the limit itself (an importer's interpolation of a 12 V input
        // may give 12.000000000000002 V): the clamp applies either way.
        if v_m.abs() <= self.v_max * (1.0 + SATURATION_NOTICE) {
            return None;
        }
        self.warned = true;
        Some(format!(
            "V_m = {v_m:?} V exceeds the supply limit V_max = {:?} V: the motor sees {:?} V (the \
             driver saturates; said once per instance)",
            self.v_max,
            drive(v_m, self.v_max)
        ))
    }
}

impl<M: Model> ModelExchange for BrakeFmu<M> {
    fn continuous(&self, vr: ValueReference, values: &Values) -> f64 {
        let (u, _) = self.drive(values);
        let ss = self.me_model();
        match self.layout.roles.get(vr.index()) {
            Some(&Role::Indicator) => self.indicator(values),
            // der(state k) = A_k x + B_k u
            Some(&Role::Derivative(k)) => {
                self.times_states(ss.a.row(k).iter().copied(), values) + ss.b[k] * u
            }
            Some(&Role::Drive) => u,
            _ => {
                let (row, factor) = self.output_row(vr);
                let y = self.times_states(ss.c.row(row).iter().copied(), values);
                self.physical(row, factor * (y + ss.d[row] * u))
            }
        }
    }

    fn continuous_partial(
        &self,
        unknown: ValueReference,
        known: ValueReference,
        values: &Values,
    ) -> f64 {
        if self.layout.roles.get(known.index()) == Some(&Role::Request) {
            return 0.0;
        }
        let column = self.layout.states.iter().position(|s| s.vr() == known);
        // With respect to V_m: through the clamp, whose slope is 1 within the supply limit
        // and 0 beyond it.
        let ss = self.me_model();
        let slope = self.drive(values).1;
        match self.layout.roles.get(unknown.index()) {
            // -X_w's row (a constant under the linear law); X_w does not feed through.
            Some(&Role::Indicator) => match (self.law, column) {
                (ContactLaw::Unilateral, Some(j)) => -ss.c[(TRAVEL, j)],
                _ => 0.0,
            },
            Some(&Role::Derivative(k)) => match column {
                Some(j) => ss.a[(k, j)],
                None => ss.b[k] * slope,
            },
            Some(&Role::Drive) => match column {
                Some(_) => 0.0,
                None => slope,
            },
            _ => {
                let (row, factor) = self.output_row(unknown);
                factor
                    * match column {
                        Some(j) => ss.c[(row, j)],
                        None => ss.d[row] * slope,
                    }
            }
        }
    }

    /// -X_w - CONTACT_BAND (X_w = g theta_m in ROMs 5, 6): FMI's domains z > 0 and z <= 0 are
    /// then exactly the modes, lifted (X_w < -CONTACT_BAND) and in contact, so a brake
    /// leaving rest at X_w = 0 into the disc changes no domain. Under the linear law there is
    /// no switch: -1, always.
    fn event_indicators(&self, values: &Values, out: &mut [f64]) {
        if let Some(z) = out.first_mut() {
            *z = self.indicator(values);
        }
    }

    fn update_discrete(&mut self, values: &Values, time: f64) -> DiscreteUpdate {
        DiscreteUpdate {
            next_time_event: self.brake_event_update(values, time),
            continuous_states: None,
        }
    }
}

impl<M: Model> BrakeFmu<M> {
    /// Model Exchange's event update: the pads' mode, and the ECU's instant where one is due;
    /// returns the ECU's next instant.
    fn brake_event_update(&mut self, values: &Values, time: f64) -> Option<f64> {
        if self.law == ContactLaw::Unilateral {
            self.update_pads(values);
        }
        let reading = self.me_reading(values);
        let ecu = self.ecu.as_mut()?;
        // The inputs of the Event Mode after initialization are instant 0's (as
        // `update_at_event`); the stepper holds the start state there.
        if !ecu.rerun_start(time, &self.stepper, reading.f_req)
            && let Some(passed @ 1..) = ecu.sample_due(time, reading)
        {
            self.note = Some(format!(
                "the importer's time reached {time:?} s before it handled the ECU's time \
                 events: the instant due at {:?} s ran late, and {passed} later instants of \
                 T_ctrl were passed and skipped (handle each time event at its nextEventTime)",
                ecu.instant(ecu.next_instant_index() - passed - 1)
            ));
        }
        Some(ecu.next_instant())
    }
}

impl<M: Model> BrakeFmu<M> {
    /// Co-Simulation: the step over [t, t + h], or (`to_event`) up to its first contact
    /// switch or ECU instant; the length stepped. On error nothing changes.
    #[inline]
    fn advance(
        &mut self,
        values: &Values,
        rates: &InputRates,
        t: f64,
        h: f64,
        to_event: bool,
    ) -> ModelResult<f64> {
        let result = match &mut self.ecu {
            Some(ecu) => {
                let f_req = self.layout.f_req;
                let (f, df) = (values.real(f_req), rates.rate(f_req));
                if to_event {
                    ecu.step_to_event(&mut self.stepper, t, h, f, df)
                } else {
                    ecu.step(&mut self.stepper, t, h, f, df).map(|()| h)
                }
            }
            None => {
                let v_m = self.layout.v_m;
                let (v, dv) = (values.real(v_m), rates.rate(v_m));
                if to_event {
                    let least = ewb_models::hybrid::least_progress(t);
                    self.stepper.step_to_switch(v, dv, h, least)
                } else {
                    self.stepper.step(v, dv, h).map(|()| h)
                }
                .map_err(EcuError::from)
            }
        };
        result.map_err(|e| ModelError::Refused(e.to_string()))
    }

    /// An output as the brake can give it: F_c and T_b (model row F_C) never below 0 under
    /// the unilateral law, whatever the rounding of a state a hair off the disc, and -0
    /// written +0. NaN stays NaN, for the layer to refuse.
    fn physical(&self, row: usize, y: f64) -> f64 {
        if row == ewb_models::brake::F_C && self.law == ContactLaw::Unilateral && y <= 0.0 {
            return 0.0;
        }
        y + 0.0
    }
}

#[cfg(test)]
mod tests;
