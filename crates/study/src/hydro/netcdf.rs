//! Labelled datasets (Capytaine's layout, `spamd_model::hydro::dataset`) as
//! NetCDF files: written as NetCDF-3 (64-bit offset), read from NetCDF-3 or
//! NetCDF-4/HDF5 (what Capytaine writes by default), docs/HYDRO.md
//! section 11.
//!
//! Complex variables are stored as Capytaine's export stores them: real,
//! with a leading `complex` dimension whose coordinate is `["re", "im"]`;
//! Capytaine's reader (and this one) joins them again. Text is stored as
//! NetCDF characters with a trailing `string<N>` dimension and
//! `_Encoding = "utf-8"`, which xarray decodes back to strings. Data
//! variables list their non-dimension coordinates in a `coordinates`
//! attribute, as xarray writes them, so the file opens with the same
//! coordinates.

use std::collections::BTreeSet;
use std::path::Path;

use netcdf3::{DataSet, FileWriter, Version};
use spamd_model::hydro::dataset::{AttributeValue, LabelledDataset, LabelledVariable, Values};
use spamd_model::Complex;

use crate::error::StudyError;

/// The name of the dimension that separates real and imaginary parts.
const COMPLEX_DIM: &str = "complex";

fn invalid(path: &Path, e: impl std::fmt::Display) -> StudyError {
    StudyError::Failure(format!("{}: NetCDF: {e}", path.display()))
}

/// Longest label of a text variable (at least 1: NetCDF has no empty
/// dimension of fixed size).
fn text_width(labels: &[String]) -> usize {
    labels.iter().map(String::len).max().unwrap_or(0).max(1)
}

/// The `coordinates` attribute of a data variable: every non-dimension
/// coordinate whose dimensions it has (scalars included), sorted.
fn coordinates_of(dataset: &LabelledDataset, var: &LabelledVariable) -> String {
    let names: BTreeSet<&str> = dataset
        .variables
        .iter()
        .filter(|c| c.coordinate && c.dimensions != [c.name.clone()])
        .filter(|c| c.dimensions.iter().all(|d| var.dimensions.contains(d)))
        .map(|c| c.name.as_str())
        .collect();
    names.into_iter().collect::<Vec<_>>().join(" ")
}

/// Writes `dataset` to `path` (replaced atomically: written beside it, then
/// renamed).
pub fn write_netcdf(dataset: &LabelledDataset, path: &Path) -> Result<(), StudyError> {
    let bad = |e: netcdf3::InvalidDataSet| invalid(path, format!("{e:?}"));
    let mut def = DataSet::new();
    for (name, len) in &dataset.dimensions {
        def.add_fixed_dim(name, *len).map_err(bad)?;
    }
    let has_complex = dataset
        .variables
        .iter()
        .any(|v| matches!(v.values, Values::Complex(_)));
    let mut variables: Vec<LabelledVariable> = dataset.variables.clone();
    if has_complex {
        def.add_fixed_dim(COMPLEX_DIM, 2).map_err(bad)?;
        variables.push(LabelledVariable {
            name: COMPLEX_DIM.to_owned(),
            dimensions: vec![COMPLEX_DIM.to_owned()],
            values: Values::Text(vec!["re".to_owned(), "im".to_owned()]),
            attributes: Vec::new(),
            coordinate: true,
        });
    }
    let mut string_dims = BTreeSet::new();
    for var in &variables {
        let mut dims: Vec<String> = var.dimensions.clone();
        match &var.values {
            Values::Real(_) => def.add_var_f64(&var.name, &dims).map_err(bad)?,
            Values::Complex(_) => {
                dims.insert(0, COMPLEX_DIM.to_owned());
                def.add_var_f64(&var.name, &dims).map_err(bad)?;
            }
            Values::Text(labels) => {
                let width = text_width(labels);
                let dim = format!("string{width}");
                if string_dims.insert(width) {
                    def.add_fixed_dim(&dim, width).map_err(bad)?;
                }
                dims.push(dim);
                def.add_var_u8(&var.name, &dims).map_err(bad)?;
                def.add_var_attr_string(&var.name, "_Encoding", "utf-8")
                    .map_err(bad)?;
            }
        }
        for (key, value) in &var.attributes {
            match value {
                AttributeValue::Text(t) => def.add_var_attr_string(&var.name, key, t),
                AttributeValue::Real(x) => def.add_var_attr_f64(&var.name, key, vec![*x]),
            }
            .map_err(bad)?;
        }
        if !var.coordinate {
            let coords = coordinates_of(dataset, var);
            if !coords.is_empty() {
                def.add_var_attr_string(&var.name, "coordinates", coords)
                    .map_err(bad)?;
            }
        }
    }
    for (key, value) in &dataset.attributes {
        match value {
            AttributeValue::Text(t) => def.add_global_attr_string(key, t),
            AttributeValue::Real(x) => def.add_global_attr_f64(key, vec![*x]),
        }
        .map_err(bad)?;
    }

    let tmp = path.with_extension("nc.writing");
    let written = (|| -> Result<(), netcdf3::WriteError> {
        let mut writer = FileWriter::open(&tmp)?;
        writer.set_def(&def, Version::Offset64Bit, 0)?;
        for var in &variables {
            match &var.values {
                Values::Real(v) => writer.write_var_f64(&var.name, v)?,
                Values::Complex(v) => {
                    let parts: Vec<f64> = v
                        .iter()
                        .map(|z| z.re)
                        .chain(v.iter().map(|z| z.im))
                        .collect();
                    writer.write_var_f64(&var.name, &parts)?;
                }
                Values::Text(labels) => {
                    let width = text_width(labels);
                    let mut bytes = vec![0u8; labels.len() * width];
                    for (i, label) in labels.iter().enumerate() {
                        bytes[i * width..i * width + label.len()].copy_from_slice(label.as_bytes());
                    }
                    writer.write_var_u8(&var.name, &bytes)?;
                }
            }
        }
        writer.close()
    })();
    if let Err(e) = written {
        let _ = std::fs::remove_file(&tmp);
        return Err(invalid(path, format!("{e:?}")));
    }
    std::fs::rename(&tmp, path).map_err(|e| StudyError::io(path, e))
}

/// Reads the bytes of a NetCDF file (NetCDF-3 or NetCDF-4; `path` only
/// names it in errors) into a labelled dataset:
/// every variable as numbers or labels, with variables split along a
/// `complex` dimension joined into complex values again (the `complex`
/// coordinate itself dropped). Whether a variable is a coordinate follows
/// xarray: a variable named after its only dimension, or one listed in a
/// data variable's `coordinates` attribute.
pub(crate) fn read_netcdf(bytes: &[u8], path: &Path) -> Result<LabelledDataset, StudyError> {
    use netcdf_reader::{NcFile, NcType};
    let file = NcFile::from_bytes(bytes).map_err(|e| invalid(path, e))?;
    let dimensions: Vec<(String, usize)> = file
        .dimensions()
        .map_err(|e| invalid(path, e))?
        .iter()
        .filter(|d| d.name != COMPLEX_DIM)
        .map(|d| (d.name.clone(), d.size as usize))
        .collect();
    let text_attr = |attrs: &[netcdf_reader::NcAttribute], name: &str| -> Option<String> {
        attrs
            .iter()
            .find(|a| a.name == name)
            .and_then(|a| a.value.as_string())
    };
    let all = file.variables().map_err(|e| invalid(path, e))?;
    let listed: BTreeSet<String> = all
        .iter()
        .filter_map(|v| text_attr(v.attributes(), "coordinates"))
        .flat_map(|s| s.split_whitespace().map(str::to_owned).collect::<Vec<_>>())
        .collect();
    let mut variables = Vec::new();
    for var in all {
        let name = var.name().to_owned();
        if name == COMPLEX_DIM {
            continue;
        }
        let mut dims: Vec<String> = var.dimensions().iter().map(|d| d.name.clone()).collect();
        let values = match var.dtype() {
            NcType::Char | NcType::String => {
                if matches!(var.dtype(), NcType::Char) {
                    dims.pop();
                }
                let labels = file
                    .read_variable_as_strings(&name)
                    .map_err(|e| invalid(path, format!("{name}: {e}")))?;
                Values::Text(labels)
            }
            _ => {
                let data = file
                    .read_variable_as_f64(&name)
                    .map_err(|e| invalid(path, format!("{name}: {e}")))?;
                let flat: Vec<f64> = data.iter().copied().collect();
                match dims.iter().position(|d| d == COMPLEX_DIM) {
                    None => Values::Real(flat),
                    Some(axis) => {
                        dims.remove(axis);
                        Values::Complex(join_complex(&flat, &var.shape(), axis))
                    }
                }
            }
        };
        let attributes = var
            .attributes()
            .iter()
            .filter(|a| !a.name.starts_with('_') && a.name != "coordinates")
            .filter_map(|a| {
                let value = match a.value.as_string() {
                    Some(t) => AttributeValue::Text(t),
                    None => AttributeValue::Real(a.value.as_f64()?),
                };
                Some((a.name.clone(), value))
            })
            .collect();
        let coordinate = dims == [name.clone()] || listed.contains(&name);
        variables.push(LabelledVariable {
            name,
            dimensions: dims,
            values,
            attributes,
            coordinate,
        });
    }
    let attributes = file
        .global_attributes()
        .map_err(|e| invalid(path, e))?
        .iter()
        .filter_map(|a| {
            let value = match a.value.as_string() {
                Some(t) => AttributeValue::Text(t),
                None => AttributeValue::Real(a.value.as_f64()?),
            };
            Some((a.name.clone(), value))
        })
        .collect();
    Ok(LabelledDataset {
        dimensions,
        variables,
        attributes,
    })
}

/// Joins values stored with a `complex` axis of length 2 (`re`, `im`) at
/// `axis` of `shape` (row-major) into complex values over the other axes.
fn join_complex(flat: &[f64], shape: &[u64], axis: usize) -> Vec<Complex> {
    let outer: usize = shape[..axis].iter().map(|&s| s as usize).product();
    let inner: usize = shape[axis + 1..].iter().map(|&s| s as usize).product();
    let mut out = Vec::with_capacity(outer * inner);
    for o in 0..outer {
        for i in 0..inner {
            let re = flat[(o * 2) * inner + i];
            let im = flat[(o * 2 + 1) * inner + i];
            out.push(Complex::new(re, im));
        }
    }
    out
}
