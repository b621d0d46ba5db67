//! The committed modelDescription files, and the interface the seven FMUs share.
use ewb::ModelId;
use ewb::brake_fmu::{info, model_description};
use ewb::fmi::variables::Value;

#[test]
fn committed_model_descriptions_are_what_the_code_generates() {
    for id in ModelId::ALL {
        let path = format!(
            "{}/modelDescription/{}.xml",
            concat!(env!("CARGO_MANIFEST_DIR"), "/../.."),
            id.name()
        );
        let committed = std::fs::read_to_string(&path).unwrap_or_default();
        assert!(
            committed == model_description(id),
            "{path} differs from the generated one; regenerate with \
             `cargo run --release --bin ewb-fmu -- model-description --out modelDescription`"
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
        // The common table, the declared step size last (issue 33); after it, each model's
        // state derivatives (ME), then FMI 3.0's time and event indicator.
        let common = ewb::brake_fmu::common_variables();
        assert_eq!(i.variables.len(), common + id.order() + 2);
        assert_eq!(i.variables[common - 1].name, "prepared_step_size", "{id}");
        let fmi3: Vec<_> = i
            .variables
            .iter()
            .filter(|v| v.fmi3_only)
            .map(|v| v.name)
            .collect();
        assert_eq!(fmi3, ["time", "contact_indicator"], "{id}");
        assert!(
            i.variables.iter().rev().take(2).all(|v| v.fmi3_only),
            "{id}: at the end"
        );
        for (a, b) in i.variables.iter().zip(&base.variables).take(common) {
            assert_eq!(
                (a.name, a.causality, a.variability, a.kind),
                (b.name, b.causality, b.variability, b.kind),
                "{id}"
            );
            // Start values agree, except that a state has one (0) and a computed output none.
            let is_state = id.states().contains(&a.name);
            match a.causality {
                ewb::fmi::variables::Causality::Output => {
                    assert_eq!(a.start, is_state.then_some(Value::Real(0.0)));
                }
                _ => assert_eq!(a.start, b.start, "{id} {}", a.name),
            }
        }
        // Neglected parameters say so.
        for n in id.neglects() {
            let v = i
                .variable(i.value_reference(n.parameter()).unwrap())
                .unwrap();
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
            .contains(&ewb::brake::Neglected::MotorInductance);
        let i = ewb::brake_fmu::described_info(id);
        let vr = |name| i.value_reference(name).unwrap();
        let deps = |name| {
            &i.output_dependencies
                .iter()
                .find(|(v, _)| *v == vr(name))
                .unwrap()
                .1
        };
        // I_m depends on V_m exactly where it feeds through; F_c never does, but depends on
        // the states that make X_w.
        assert_eq!(deps("I_m").contains(&vr("V_m")), feeds, "{id}");
        assert!(
            !deps("F_c").contains(&vr("V_m")) && !deps("F_c").is_empty(),
            "{id}"
        );
        for d in deps("F_c") {
            assert!(i.states.contains(d), "{id}: F_c depends on a state");
        }
        assert!(xml.contains("<Derivatives>"), "{id}");
    }
}

#[test]
fn every_state_has_its_derivative_variable() {
    for id in ModelId::ALL {
        let info = info(id);
        let derivatives = info.derivatives();
        assert_eq!(derivatives.len(), info.states.len(), "{id}");
        for (&state, &der) in info.states.iter().zip(&derivatives) {
            let name = info.variable(state).unwrap().name;
            assert_eq!(
                info.variable(der).unwrap().name,
                format!("der({name})"),
                "{id}"
            );
        }
    }
}

/// The documentation's facts that the code defines: the blob's format and where the
/// derivative variables start (the README said format 2 and 26 after both had changed).
#[test]
fn the_docs_state_the_blob_format_and_derivative_references_of_the_code() {
    let doc = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../docs/fmi-behaviour.md"
    ))
    .unwrap();
    let format = format!(
        "a versioned blob (format {})",
        ewb::fmi::snapshot::STATE_VERSION
    );
    assert!(
        doc.contains(&format),
        "docs/fmi-behaviour.md lacks {format:?}"
    );
    let first = format!(
        "(value references from {})",
        ewb::brake_fmu::common_variables()
    );
    assert!(
        doc.contains(&first),
        "docs/fmi-behaviour.md lacks {first:?}"
    );
}

/// The README stays a page a newcomer reads top to bottom (at most 250 lines), and every
/// relative link of the README and of docs/ names a file that exists.
#[test]
fn the_readme_is_short_and_every_link_of_the_docs_resolves() {
    let root = std::path::Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../.."));
    let readme = std::fs::read_to_string(root.join("README.md")).unwrap();
    assert!(
        readme.lines().count() <= 250,
        "the README has {} lines",
        readme.lines().count()
    );
    let mut pages = vec![(root.to_path_buf(), readme)];
    for entry in std::fs::read_dir(root.join("docs")).unwrap() {
        let path = entry.unwrap().path();
        pages.push((root.join("docs"), std::fs::read_to_string(&path).unwrap()));
    }
    for (dir, text) in &pages {
        for link in text.split("](").skip(1) {
            let target = link.split([')', '#']).next().unwrap();
            if target.is_empty() || target.contains("://") {
                continue;
            }
            assert!(
                dir.join(target).exists(),
                "{}: a link to {target}",
                dir.display()
            );
        }
    }
}

/// The variable table of docs/interface.md is the FMUs' table: each row of one value
/// reference names the variable there, with its causality, unit and (but for a state) its
/// start value; each row of
/// a range names the variables of that range in order.
#[test]
fn the_docs_variable_table_is_the_fmus_table() {
    use ewb::fmi::variables::Kind;
    let doc = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../docs/interface.md"
    ))
    .unwrap();
    let info = info(ModelId::Benchmark);
    let mut rows = 0;
    for line in doc.lines().filter(|l| l.starts_with("| ")) {
        let cells: Vec<&str> = line.trim_matches('|').split('|').map(str::trim).collect();
        let Some((first, last)) = cells[0]
            .split_once('-')
            .map_or(Some((cells[0], cells[0])), Some)
            .and_then(|(a, b)| Some((a.parse::<usize>().ok()?, b.parse::<usize>().ok()?)))
        else {
            continue;
        };
        rows += 1;
        let names: Vec<&str> = (first..=last).map(|k| info.variables[k].name).collect();
        assert_eq!(cells[1].split(' ').collect::<Vec<_>>(), names, "{line}");
        let v = &info.variables[first];
        assert!(cells[2].starts_with(v.causality.name()), "{line}");
        if first == last {
            if let Kind::Real { unit, .. } = v.kind {
                assert_eq!(cells[3], unit, "{line}");
            }
            // An output's start is a state's, which differs by model (the text says so).
            if v.causality != ewb::fmi::variables::Causality::Output {
                let start = v.start.as_ref().map(Value::shown).unwrap_or_default();
                assert_eq!(cells[4], start, "{line}");
            }
        }
    }
    assert!(rows >= 20, "only {rows} rows of the table were read");
}
