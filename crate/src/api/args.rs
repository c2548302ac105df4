//! Values of the command line's flags as text: the parsers its flag declarations name (the
//! queries here derive their flags, so a query's fields are declared once for both faces).

/// A finite number (NaN and infinities are refused, as the page refuses them).
pub fn finite(text: &str) -> Result<f64, String> {
    text.trim()
        .parse::<f64>()
        .ok()
        .filter(|x| x.is_finite())
        .ok_or_else(|| format!("'{text}' is not a finite number"))
}

/// A serde enum by its name (`us76`, `parker-fit`, `coupled`, ...).
pub fn choice<T: serde::de::DeserializeOwned>(text: &str) -> Result<T, String> {
    crate::names::parse(text)
}

/// A JSON object's fields (serde would read an array as the fields in order: `[0.5]` as
/// the first field, `[]` as the defaults).
pub fn json_object<T: serde::de::DeserializeOwned>(text: &str) -> Result<T, String> {
    let value: serde_json::Value = serde_json::from_str(text).map_err(|e| e.to_string())?;
    if !value.is_object() {
        return Err(format!(
            "'{text}' is not a JSON object ({{\"name\": value, ...}})"
        ));
    }
    serde_json::from_value(value).map_err(|e| e.to_string())
}
