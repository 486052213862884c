//! The committed model description against the variable table: the file in
//! `modelDescription/` is the one the generator writes, and it lists every variable and output.

#[test]
fn the_committed_model_description_is_the_generated_one() {
    let committed = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/modelDescription/modelDescription.xml"
    ))
    .expect("modelDescription/modelDescription.xml is committed");
    let generated = hipwear::fmi2::xml::model_description();
    assert!(
        committed == generated,
        "modelDescription/modelDescription.xml is stale: regenerate it with `cargo run --release -- describe --xml > modelDescription/modelDescription.xml`"
    );
}

#[test]
fn the_model_description_lists_every_variable_and_output() {
    let xml = hipwear::fmi2::xml::model_description();
    let table = hipwear::fmi2::variables::variables();
    assert_eq!(xml.matches("<ScalarVariable ").count(), table.len());
    let outputs = table
        .iter()
        .filter(|v| v.causality == hipwear::fmi2::variables::Causality::Output)
        .count();
    let structure = &xml[xml.find("<ModelStructure>").unwrap()..];
    let (outs, initial) = structure.split_once("<InitialUnknowns>").unwrap();
    assert_eq!(outs.matches("<Unknown ").count(), outputs);
    assert_eq!(initial.matches("<Unknown ").count(), outputs);
    assert!(xml.contains(hipwear::fmi2::xml::guid()));
    for needle in [
        "canHandleVariableCommunicationStepSize=\"true\"",
        "canInterpolateInputs=\"true\"",
        "canGetAndSetFMUstate=\"true\"",
        "canSerializeFMUstate=\"true\"",
        "needsExecutionTool=\"false\"",
        "<DefaultExperiment startTime=\"0\" stopTime=\"1.1\" stepSize=\"0.001\"/>",
        "<DisplayUnit name=\"deg\"",
        "<DisplayUnit name=\"MPa\"",
        "<DisplayUnit name=\"mm\"",
        "<SimpleType name=\"WearLaw\">",
    ] {
        assert!(xml.contains(needle), "{needle}");
    }
}
