//! The committed modelDescription files, and the interface the seven FMUs share.
use ewb::ModelId;
use ewb::brake_fmu::{info, model_description};

#[test]
fn committed_model_descriptions_are_what_the_code_generates() {
    for id in ModelId::ALL {
        let path = format!(
            "{}/modelDescription/{}.xml",
            env!("CARGO_MANIFEST_DIR"),
            id.name()
        );
        let committed = std::fs::read_to_string(&path).unwrap_or_default();
        assert!(
            committed == model_description(id),
            "{path} differs from the generated one; regenerate with \
             `cargo run --release --bin ewb -- model-description --out modelDescription`"
        );
    }
}

#[test]
fn all_seven_share_one_interface() {
    let base = info(ModelId::Benchmark);
    let mut guids = vec![];
    for id in ModelId::ALL {
        let i = info(id);
        assert_eq!(i.model_identifier, id.name());
        assert_eq!(i.variables.len(), base.variables.len());
        for (a, b) in i.variables.iter().zip(&base.variables) {
            assert_eq!(
                (a.name, a.causality, a.variability, a.kind, a.start),
                (b.name, b.causality, b.variability, b.kind, b.start),
                "{id}"
            );
        }
        // Neglected parameters say so.
        for n in id.neglects() {
            let v = &i.variables[i.value_reference(n.parameter()).unwrap()];
            assert!(
                v.description.contains("ignored by this model"),
                "{id} {}",
                v.name
            );
        }
        assert!(i.description.contains(&format!("order {}", id.order())));
        assert_eq!(i.guid, info(id).guid, "the GUID is deterministic");
        guids.push(i.guid);
    }
    guids.sort();
    guids.dedup();
    assert_eq!(guids.len(), 7, "each model has its own GUID");
}

#[test]
fn output_dependencies_follow_the_feed_through() {
    for id in ModelId::ALL {
        let xml = model_description(id);
        let feeds = id
            .neglects()
            .contains(&ewb::models::Neglected::MotorInductance);
        // I_m is variable 8 (1-based); V_m is variable 1.
        let expected = if feeds {
            r#"<Unknown index="8" dependencies="1"/>"#
        } else {
            r#"<Unknown index="8" dependencies=""/>"#
        };
        assert!(xml.contains(expected), "{id}");
        assert!(
            xml.contains(r#"<Unknown index="2" dependencies=""/>"#),
            "{id}: F_c"
        );
    }
}
