//! Reading a record line into its typed record: the header and the body
//! in one pass ([`Tap`]), a failed case or an infeasible design through
//! the derived layout.

use std::path::Path;

use serde_json::de::SliceRead;

use super::record::{Outcome, Record};
use super::tap::{HeaderSlots, Tap};
use crate::error::StudyError;
use crate::kinds::kind::Kind;

/// The deserializer [`record_from_line`] hands a body reader: the line
/// with the header's fields taken out.
/// (`'a`: the line; `'m`, `'h`: the borrows of the pass.)
type LineTap<'a, 'm, 'h> = Tap<'h, &'m mut serde_json::Deserializer<SliceRead<'a>>>;

/// The record of a JSON line, as deserialising it would give, but a
/// body (the common case) read by `body` in the same pass as the header
/// and without the buffering of the flattened, untagged layout (the
/// whole record copied once per field group and per variant tried). A
/// line that may be a failed case or an infeasible design (it holds
/// `"error":` or `"feasible":false` anywhere) is deserialised whole.
pub(crate) fn record_from_line<'a, B: serde::de::DeserializeOwned>(
    line: &'a [u8],
    body: impl for<'m, 'h> FnOnce(LineTap<'a, 'm, 'h>) -> Result<B, serde_json::Error>,
) -> Result<Record<B>, serde_json::Error> {
    let special = |needle: &[u8]| memchr::memmem::find(line, needle).is_some();
    if special(b"\"error\":") || special(b"\"feasible\":false") {
        return serde_json::from_slice(line);
    }
    let mut de = serde_json::Deserializer::from_slice(line);
    let mut head = HeaderSlots::default();
    let body = body(Tap {
        inner: &mut de,
        head: &mut head,
    })?;
    de.end()?;
    Ok(Record {
        header: head.header()?,
        outcome: Outcome::Done(body),
    })
}

/// The record of a line of `kind`'s results ([`record_from_line`] with the
/// kind's [`Kind::read_body`]).
pub(crate) fn read_record<K: Kind>(
    kind: &K,
    line: &[u8],
) -> Result<Record<K::Body>, serde_json::Error> {
    record_from_line(line, |tap| kind.read_body(tap))
}

/// A record of the results file `path` that does not parse: the file was
/// damaged or edited (spamd reads back every line it writes the same way).
pub(super) fn bad_record(
    path: &Path,
    case: usize,
) -> impl FnOnce(serde_json::Error) -> StudyError + '_ {
    move |e| {
        StudyError::Failure(format!(
            "{}: the record of case {case} does not parse ({e}): the file is damaged or was edited",
            path.display()
        ))
    }
}

#[cfg(test)]
mod tests {
    use std::collections::BTreeMap;

    use serde::{Deserialize, Serialize};

    use super::*;

    /// A body with a nested object, as the kinds' bodies have.
    #[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
    struct Body {
        power_w: f64,
        generic: BTreeMap<String, f64>,
    }

    /// [`record_from_line`] reads every outcome as deserialising the
    /// line does: a body, a failed case and an infeasible design.
    #[test]
    fn prop_record_from_line_matches_the_derived_layout() {
        let lines = [
            r#"{"case":3,"variant":1,"buoy":"spamd","parameters":{"buoy.radius_m":5.0},"power_w":1.5,"generic":{"power_w":2.0}}"#,
            r#"{"case":4,"variant":1,"buoy":"spamd","parameters":{},"error":"the result is not finite: power_w"}"#,
            r#"{"case":5,"variant":2,"buoy":"spamd","parameters":{"buoy.radius_m":3.0},"feasible":false,"infeasible":{"field":"buoy.offset_radius_m","value":4.5,"rule":"must be <= radius_m"},"omega_rad_s":0.5}"#,
            // A key with an escape, the header after the body's fields.
            r#"{"power\u005fw":1.5,"generic":{"power_w":2.0},"case":6,"variant":0,"buoy":"b","parameters":{},"descriptors":null}"#,
            // "error" quoted inside a string value: still a body.
            r#"{"case":7,"variant":0,"buoy":"\"error\": no","parameters":{},"power_w":1.5,"generic":{}}"#,
        ];
        for line in lines {
            let derived: Record<Body> = serde_json::from_str(line).unwrap();
            let fast =
                record_from_line::<Body>(line.as_bytes(), |tap| Body::deserialize(tap)).unwrap();
            assert_eq!(
                serde_json::to_string(&fast).unwrap(),
                serde_json::to_string(&derived).unwrap(),
                "{line}"
            );
            assert_eq!(fast.failed(), derived.failed(), "{line}");
        }
        // A body without its header is refused, naming the field.
        let headless = br#"{"variant":0,"buoy":"b","parameters":{},"power_w":1.5,"generic":{}}"#;
        let e = record_from_line::<Body>(headless, |tap| Body::deserialize(tap)).unwrap_err();
        assert!(e.to_string().contains("missing field `case`"), "{e}");
    }
}
