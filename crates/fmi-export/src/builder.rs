//! An FMU's fixed facts built step by step: identity first, the rest with defaults (no units,
//! enumerations, dependencies or event indicators; Model Exchange as [`info_of`](crate::model::info_of) finds it).

use crate::variables::{
    Capabilities, EnumerationType, Experiment, FmuInfo, Unit, ValueReference, Variable, stable_guid,
};

/// Builds an [`FmuInfo`]; see [`FmuInfo::builder`].
#[derive(Clone, Debug)]
pub struct FmuInfoBuilder {
    info: FmuInfo,
}

impl FmuInfo {
    /// The facts of the FMU `model_identifier` of `version`, whose serialised states start
    /// with `state_magic`. The model name defaults to the identifier, the GUID to a stable
    /// one of identifier and version, the generation tool to the identifier and version.
    pub fn builder(
        model_identifier: &'static str,
        version: &'static str,
        state_magic: [u8; 8],
    ) -> FmuInfoBuilder {
        FmuInfoBuilder {
            info: FmuInfo {
                model_identifier,
                model_name: model_identifier.to_string(),
                description: String::new(),
                version,
                guid: stable_guid(&format!("{model_identifier}:{version}")),
                capabilities: Capabilities::default(),
                generation_tool: format!("{model_identifier} {version}"),
                state_magic,
                variables: Vec::new(),
                units: Vec::new(),
                enumerations: Vec::new(),
                log_categories: Vec::new(),
                default_experiment: Experiment {
                    start: 0.0,
                    stop: 1.0,
                    step: 1e-3,
                },
                output_dependencies: Vec::new(),
                initial_dependencies: Vec::new(),
                states: Vec::new(),
                derivative_dependencies: Vec::new(),
                event_indicators: 0,
                model_exchange: false,
            },
        }
    }
}

impl FmuInfoBuilder {
    /// The model's name (modelName).
    #[must_use]
    pub fn model_name(mut self, name: impl Into<String>) -> Self {
        self.info.model_name = name.into();
        self
    }

    /// What the model is, in a sentence.
    #[must_use]
    pub fn description(mut self, text: impl Into<String>) -> Self {
        self.info.description = text.into();
        self
    }

    /// The GUID (the instantiation token of FMI 3.0).
    #[must_use]
    pub fn guid(mut self, guid: impl Into<String>) -> Self {
        self.info.guid = guid.into();
        self
    }

    /// What the model can do.
    #[must_use]
    pub fn capabilities(mut self, capabilities: Capabilities) -> Self {
        self.info.capabilities = capabilities;
        self
    }

    /// The tool that generated the FMU (generationTool).
    #[must_use]
    pub fn generation_tool(mut self, tool: impl Into<String>) -> Self {
        self.info.generation_tool = tool.into();
        self
    }

    /// The table of variables: value reference k is the k-th.
    #[must_use]
    pub fn variables(mut self, variables: Vec<Variable>) -> Self {
        self.info.variables = variables;
        self
    }

    /// The units the variables use.
    #[must_use]
    pub fn units(mut self, units: Vec<Unit>) -> Self {
        self.info.units = units;
        self
    }

    /// The declared enumeration types.
    #[must_use]
    pub fn enumerations(mut self, enumerations: Vec<EnumerationType>) -> Self {
        self.info.enumerations = enumerations;
        self
    }

    /// (name, description) of the log categories.
    #[must_use]
    pub fn log_categories(mut self, categories: &[(&'static str, &'static str)]) -> Self {
        self.info.log_categories = categories.to_vec();
        self
    }

    /// The default experiment: start and stop time and step size \[s\].
    #[must_use]
    pub fn default_experiment(mut self, start: f64, stop: f64, step: f64) -> Self {
        self.info.default_experiment = Experiment { start, stop, step };
        self
    }

    /// The continuous states (Model Exchange), in the model's order.
    #[must_use]
    pub fn states(mut self, states: Vec<ValueReference>) -> Self {
        self.info.states = states;
        self
    }

    /// For each output, the inputs it depends on directly.
    #[must_use]
    pub fn output_dependencies(
        mut self,
        dependencies: Vec<(ValueReference, Vec<ValueReference>)>,
    ) -> Self {
        self.info.output_dependencies = dependencies;
        self
    }

    /// For each state derivative, the states and inputs it depends on.
    #[must_use]
    pub fn derivative_dependencies(
        mut self,
        dependencies: Vec<(ValueReference, Vec<ValueReference>)>,
    ) -> Self {
        self.info.derivative_dependencies = dependencies;
        self
    }

    /// For each initial unknown, what it depends on at initialization (`None`: everything).
    #[must_use]
    pub fn initial_dependencies(
        mut self,
        dependencies: Vec<(ValueReference, Option<Vec<ValueReference>>)>,
    ) -> Self {
        self.info.initial_dependencies = dependencies;
        self
    }

    /// The number of event indicators (Model Exchange).
    #[must_use]
    pub fn event_indicators(mut self, count: usize) -> Self {
        self.info.event_indicators = count;
        self
    }

    /// The facts.
    ///
    /// # Panics
    /// If a variable every FMI version declares follows one declared for FMI 3.0 only: those
    /// stay at the table's end, so that FMI 2.0's value references and the serialised FMU
    /// states, which hold the variables of every version, are those of FMI 3.0 too.
    pub fn build(self) -> FmuInfo {
        let vars = &self.info.variables;
        if let Some(w) = vars.windows(2).find(|w| w[0].fmi3_only && !w[1].fmi3_only) {
            panic!(
                "{}: variable {} (every FMI version) follows {} (FMI 3.0 only): declare the \
                 FMI 3.0 variables last",
                self.info.model_identifier, w[1].name, w[0].name
            );
        }
        self.info
    }
}

#[cfg(test)]
mod tests {
    use crate::variables::{Causality, FmuInfo, Initial, Kind, Value, Variability, Variable};

    /// Causality and initial are written as declared: the constructors declare the usual
    /// ones, and a calculated parameter or an approximate start is declared, not inferred.
    #[test]
    fn causality_and_initial_are_written_as_declared() {
        let real = Kind::Real {
            unit: "1",
            display_unit: None,
            min: None,
            max: None,
        };
        let mut calculated = Variable::new(
            "k",
            Causality::CalculatedParameter,
            Variability::Fixed,
            real,
        );
        calculated.initial = Some(Initial::Calculated);
        let mut guess = Variable::state("x2", real, 1.0);
        guess.initial = Some(Initial::Approx);
        let info = FmuInfo::builder("Declared", "1", *b"DECLARED")
            .variables(vec![
                Variable::parameter("p", real, Value::Real(2.0)),
                Variable::input("u", real, Value::Real(0.0)),
                Variable::output("y", real),
                Variable::state("x", real, 0.0),
                calculated,
                guess,
            ])
            .build();
        let xml = crate::fmi2::description::model_description(&info);
        for (name, attributes) in [
            (
                "p",
                r#"causality="parameter" variability="fixed" initial="exact""#,
            ),
            ("u", r#"causality="input" variability="continuous">"#),
            ("y", r#"causality="output" variability="continuous">"#),
            (
                "x",
                r#"causality="output" variability="continuous" initial="exact""#,
            ),
            (
                "k",
                r#"causality="calculatedParameter" variability="fixed" initial="calculated""#,
            ),
            (
                "x2",
                r#"causality="output" variability="continuous" initial="approx""#,
            ),
        ] {
            let line = xml
                .lines()
                .find(|l| l.contains(&format!("name=\"{name}\"")))
                .unwrap();
            assert!(line.contains(attributes), "{line}");
        }
    }

    /// A table whose FMI 3.0-only variable is not at its end is refused when it is built:
    /// the serialised states and FMI 2.0's value references rely on the order. (Every table
    /// of this workspace builds: the FMUs' tests instantiate each.)
    #[test]
    #[should_panic(expected = "declare the FMI 3.0 variables last")]
    fn fmi3_only_variables_come_last() {
        let real = Kind::Real {
            unit: "1",
            display_unit: None,
            min: None,
            max: None,
        };
        let _ = FmuInfo::builder("Order", "1", *b"ORDERING")
            .variables(vec![
                Variable::output("z", real).fmi3_only(),
                Variable::input("u", real, Value::Real(0.0)),
            ])
            .build();
    }
}
