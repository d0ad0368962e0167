//! How a parameter struct names its OCD keys: one visitor walks every field with its full
//! key and its rule, and loading, overriding, listing, serialising and checking are all
//! visitors (spec §7).
//!
//! Parameter structs are declared with [`ocd_params!`], which writes the struct and its
//! `visit` method from one list of `field: type = "key", Rule;` lines, so a key is spelled
//! exactly once.

use crate::error::{Error, Result};

/// What a value of a field must satisfy (checked by [`check`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Rule {
    /// Any finite number.
    Finite,
    /// A finite number > 0.
    Positive,
    /// A finite number ≥ 0.
    NonNegative,
    /// Table breakpoints: at least 2 finite values, strictly increasing.
    Breakpoints,
    /// Table values: at least 2 finite values.
    Values,
    /// Table values: at least 2 finite values, each > 0.
    PositiveValues,
}

impl Rule {
    /// The text of the error message: what is allowed.
    pub fn allowed(self) -> &'static str {
        match self {
            Rule::Finite => "must be a finite number",
            Rule::Positive => "must be a finite number > 0",
            Rule::NonNegative => "must be a finite number >= 0",
            Rule::Breakpoints => "must be a list of at least 2 finite, strictly increasing numbers",
            Rule::Values => "must be a list of at least 2 finite numbers",
            Rule::PositiveValues => "must be a list of at least 2 finite numbers > 0",
        }
    }
}

/// Walks the fields of a parameter struct.
pub trait Visitor {
    /// A scalar parameter with its full OCD key.
    fn number(&mut self, key: &str, value: &mut f64, rule: Rule);
    /// A list parameter (one column of a table) with its full OCD key.
    fn table(&mut self, key: &str, value: &mut Vec<f64>, rule: Rule);
}

/// A field type the visitor knows: `f64` or `Vec<f64>`.
pub trait Field {
    /// Hands the field to the matching visitor method.
    fn accept(&mut self, key: &str, rule: Rule, v: &mut dyn Visitor);
}

impl Field for f64 {
    fn accept(&mut self, key: &str, rule: Rule, v: &mut dyn Visitor) {
        v.number(key, self, rule);
    }
}

impl Field for Vec<f64> {
    fn accept(&mut self, key: &str, rule: Rule, v: &mut dyn Visitor) {
        v.table(key, self, rule);
    }
}

/// Declares a parameter struct and its `visit(prefix, visitor)` method.
///
/// Each field line is `doc, name: type = "key suffix", Rule;`; the full key is
/// `prefix + suffix`.
macro_rules! ocd_params {
    (
        $(#[$smeta:meta])*
        pub struct $name:ident {
            $( $(#[$fmeta:meta])* $field:ident : $ty:ty = $key:literal, $rule:ident; )*
        }
    ) => {
        $(#[$smeta])*
        #[derive(Clone, Debug, Default, PartialEq)]
        pub struct $name {
            $( $(#[$fmeta])* pub $field: $ty, )*
        }

        impl $name {
            /// Hands every field, with its full key `prefix + suffix`, to `v`.
            pub fn visit(&mut self, prefix: &str, v: &mut dyn $crate::model::ocd::params::schema::Visitor) {
                $(
                    $crate::model::ocd::params::schema::Field::accept(
                        &mut self.$field,
                        &format!("{prefix}{}", $key),
                        $crate::model::ocd::params::schema::Rule::$rule,
                        v,
                    );
                )*
            }
        }
    };
}
pub(crate) use ocd_params;

/// Checks one scalar against its rule.
pub fn check_number(key: &str, value: f64, rule: Rule) -> Result<()> {
    let ok = value.is_finite()
        && match rule {
            Rule::Positive => value > 0.0,
            Rule::NonNegative => value >= 0.0,
            _ => true,
        };
    if ok {
        Ok(())
    } else {
        Err(Error::invalid(key, value, rule.allowed()))
    }
}

/// Checks one list against its rule.
pub fn check_table(key: &str, value: &[f64], rule: Rule) -> Result<()> {
    let finite = value.iter().all(|x| x.is_finite());
    let ok = value.len() >= 2
        && finite
        && match rule {
            Rule::Breakpoints => value.windows(2).all(|w| w[0] < w[1]),
            Rule::PositiveValues => value.iter().all(|&x| x > 0.0),
            _ => true,
        };
    if ok {
        Ok(())
    } else {
        Err(Error::invalid(key, format!("{value:?}"), rule.allowed()))
    }
}

/// Checks every field of a struct against its rule; stops at the first error.
#[derive(Default)]
pub struct Checker {
    /// The first error found.
    pub error: Option<Error>,
}

impl Visitor for Checker {
    fn number(&mut self, key: &str, value: &mut f64, rule: Rule) {
        if self.error.is_none() {
            self.error = check_number(key, *value, rule).err();
        }
    }

    fn table(&mut self, key: &str, value: &mut Vec<f64>, rule: Rule) {
        if self.error.is_none() {
            self.error = check_table(key, value, rule).err();
        }
    }
}

/// Collects every key.
#[derive(Default)]
pub struct KeyLister {
    /// The keys in visiting order.
    pub keys: Vec<String>,
}

impl Visitor for KeyLister {
    fn number(&mut self, key: &str, _: &mut f64, _: Rule) {
        self.keys.push(key.to_string());
    }

    fn table(&mut self, key: &str, _: &mut Vec<f64>, _: Rule) {
        self.keys.push(key.to_string());
    }
}

/// Sets the field(s) whose key matches a pattern from a value given as text.
///
/// A scalar takes a number (`1.5`, `-3e-2`); a list takes a JSON array (`[0, 100]`) or
/// comma-separated numbers (`0, 100`).
pub struct Setter<'a> {
    /// Which keys to set: exact keys, and with `matches` any the caller accepts.
    pub matches: &'a dyn Fn(&str) -> bool,
    /// The user's key, for messages.
    pub key: &'a str,
    /// The new value as text.
    pub text: &'a str,
    /// How many fields were set.
    pub count: usize,
    /// The first parse error.
    pub error: Option<Error>,
}

impl Setter<'_> {
    fn parse_number(&self, rule: Rule) -> Result<f64> {
        self.text.trim().parse::<f64>().map_err(|_| {
            Error::invalid(
                self.key,
                self.text,
                format!("is not a number; {}", rule.allowed()),
            )
        })
    }

    fn parse_list(&self, rule: Rule) -> Result<Vec<f64>> {
        let t = self.text.trim();
        let inner = t
            .strip_prefix('[')
            .and_then(|s| s.strip_suffix(']'))
            .unwrap_or(t);
        inner
            .split(',')
            .map(|part| part.trim().parse::<f64>())
            .collect::<std::result::Result<Vec<f64>, _>>()
            .map_err(|_| {
                Error::invalid(
                    self.key,
                    self.text,
                    format!(
                        "is not a list of numbers such as [0, 100]; {}",
                        rule.allowed()
                    ),
                )
            })
    }
}

impl Visitor for Setter<'_> {
    fn number(&mut self, key: &str, value: &mut f64, rule: Rule) {
        if self.error.is_none() && (self.matches)(key) {
            match self.parse_number(rule) {
                Ok(x) => {
                    *value = x;
                    self.count += 1;
                }
                Err(e) => self.error = Some(e),
            }
        }
    }

    fn table(&mut self, key: &str, value: &mut Vec<f64>, rule: Rule) {
        if self.error.is_none() && (self.matches)(key) {
            match self.parse_list(rule) {
                Ok(x) => {
                    *value = x;
                    self.count += 1;
                }
                Err(e) => self.error = Some(e),
            }
        }
    }
}
