//! `summary.json`: per-variant digests of the sorted records.

use serde_json::{json, Value};

use crate::domain::Study;

/// Summarises sorted `records` of `study`.
pub fn summarise(study: &Study, records: &[Value]) -> Value {
    let errors = records.iter().filter(|r| r["status"] == "error").count();
    // Group once: scanning every record per variant is quadratic, which
    // dominated a 1,000-design sweep's finalisation.
    let mut by_variant: Vec<Vec<&Value>> = vec![Vec::new(); study.variants.len()];
    for r in records {
        if let Some(group) = r["variant"]
            .as_u64()
            .and_then(|i| by_variant.get_mut(i as usize))
        {
            group.push(r);
        }
    }
    let variants: Vec<Value> = study
        .variants
        .iter()
        .map(|v| {
            let mine: &[&Value] = &by_variant[v.index];
            let mut s = json!({
                "variant": v.index,
                "buoy": v.buoy_name,
                "parameters": v.parameters.iter().map(|(n, x)| (n.clone(), json!(x))).collect::<serde_json::Map<_, _>>(),
                "cases": mine.len(),
            });
            crate::summary_optimise::extend(study, v, mine, &mut s);
            crate::summary_time_domain::extend(study, v, mine, &mut s);
            s
        })
        .collect();
    let ranking = crate::summary_sea::ranking(study, &variants);
    let mut summary = json!({
        "study": study.name,
        "kind": study.kind,
        "case_count": records.len(),
        "errors": errors,
        "variants": variants,
    });
    if let Some(r) = ranking {
        summary["ranked_by_annual_energy"] = r;
    }
    summary
}
