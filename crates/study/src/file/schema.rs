//! The JSON Schema of study files, generated from the wire types. A copy is
//! committed as `studies/study.schema.json`; a test fails when it is stale.

use crate::wire::StudyFile;

/// The schema as pretty JSON text with a trailing newline.
pub fn study_schema_json() -> String {
    let schema = schemars::schema_for!(StudyFile);
    serde_json::to_string_pretty(&schema).expect("schema serialises") + "\n"
}
