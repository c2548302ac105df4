//! A small, strict flag parser: `--name value` pairs, each command naming the flags it takes,
//! so that a misspelt flag is an error rather than silently ignored.

use aeroprop::Error;
use std::collections::BTreeMap;

pub struct Flags {
    values: BTreeMap<String, String>,
}

impl Flags {
    /// Parses `args` (after the subcommand), accepting only the flags in `allowed`.
    pub fn parse(args: &[String], allowed: &[&str]) -> Result<Flags, Error> {
        let mut values = BTreeMap::new();
        let mut it = args.iter();
        while let Some(flag) = it.next() {
            let name = flag
                .strip_prefix("--")
                .filter(|n| allowed.contains(n))
                .ok_or_else(|| {
                    Error::invalid(
                        flag,
                        format!(
                            "unknown argument; this command takes --{}",
                            allowed.join(", --")
                        ),
                    )
                })?;
            let value = it
                .next()
                .ok_or_else(|| Error::invalid(flag, "needs a value"))?;
            if values.insert(name.to_string(), value.clone()).is_some() {
                return Err(Error::invalid(flag, "given twice"));
            }
        }
        Ok(Flags { values })
    }

    pub fn text(&self, name: &str) -> Option<&str> {
        self.values.get(name).map(String::as_str)
    }

    pub fn number(&self, name: &str) -> Result<Option<f64>, Error> {
        self.text(name)
            .map(|v| {
                v.parse::<f64>()
                    .ok()
                    .filter(|x| x.is_finite())
                    .ok_or_else(|| {
                        Error::invalid(format!("--{name}"), format!("'{v}' is not a number"))
                    })
            })
            .transpose()
    }

    pub fn required_number(&self, name: &str) -> Result<f64, Error> {
        self.number(name)?
            .ok_or_else(|| Error::invalid(format!("--{name}"), "is required"))
    }

    /// A value parsed as a serde enum by its kebab-case name (`us76`, `parker-fit`, ...).
    pub fn choice<T: serde::de::DeserializeOwned>(&self, name: &str) -> Result<Option<T>, Error> {
        self.text(name)
            .map(|v| {
                serde_json::from_value(serde_json::Value::String(v.to_string()))
                    .map_err(|e| Error::invalid(format!("--{name}"), e.to_string()))
            })
            .transpose()
    }
}
