//! The glue's own tests: every model finds its variables.
use super::*;

/// Every variable the glue needs is in every model's table, and every output and
/// derivative has its role.
#[test]
fn every_model_finds_its_layout() {
    for id in ModelId::ALL {
        let info = info(id);
        struct LayoutOf<'a>(&'a FmuInfo);
        impl ewb_models::brake::ModelVisitor for LayoutOf<'_> {
            type Output = ModelResult<Layout>;
            fn visit<M: Model>(self) -> ModelResult<Layout> {
                Layout::of::<M>(self.0)
            }
        }
        let layout = id.visit(LayoutOf(&info)).unwrap();
        assert_eq!(layout.states.len(), id.order(), "{id}");
        for (v, role) in info.variables.iter().zip(&layout.roles) {
            let expected = match (v.causality, *role) {
                // T_b is F_c's row times the torque factor; the others their own row.
                (Causality::Output, Role::Output { row, torque }) => {
                    ewb_models::brake::OUTPUTS[row] == if torque { "F_c" } else { v.name }
                }
                (Causality::Output, Role::Drive) => v.name == "V_drive",
                (Causality::Local, Role::Derivative(k)) => {
                    v.name == format!("der({})", id.states()[k])
                }
                (Causality::Input, Role::Request) => v.name == "F_req",
                (Causality::Local, Role::Indicator) => v.name == table::CONTACT_INDICATOR,
                (Causality::Independent, Role::Value) => v.name == "time",
                (Causality::Input | Causality::Parameter, Role::Value) => true,
                _ => false,
            };
            assert!(expected, "{id} {}: {role:?}", v.name);
        }
    }
}
