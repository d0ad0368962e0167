//! The words of each setting beside its field: [`settings_group!`] declares a group's struct
//! and, from the same lines, its [`Field`] table (name, label, unit, help from the doc
//! comment, choices, and the flat key the setting had before the groups), in field order.

/// One setting of a group, as the editor, the difference texts and the key migration read it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Field {
    /// The field's serde name within its group (`max_s`).
    pub name: &'static str,
    /// What the editor calls it.
    pub label: &'static str,
    /// Its unit ("" for none, "–" for a plain ratio).
    pub unit: &'static str,
    /// The lines of its doc comment.
    pub help: &'static [&'static str],
    /// For a choice: each allowed value with what the editor shows for it.
    pub options: &'static [(&'static str, &'static str)],
    /// Its key under `maneuver` before the settings were grouped (`settle_max_s`,
    /// `hold.move_s`), still read from old files, links and `--set`; "" for a setting that
    /// is newer than the groups.
    pub old: &'static str,
}

impl Field {
    /// The doc comment as one paragraph.
    pub fn help_text(&self) -> String {
        self.help
            .iter()
            .map(|l| l.trim())
            .filter(|l| !l.is_empty())
            .collect::<Vec<_>>()
            .join(" ")
    }
}

/// A group of settings: its key under `maneuver`, its title and its fields.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Group {
    /// The key (`settle`); "" for the settings directly under `maneuver`.
    pub key: &'static str,
    /// What the editor calls it.
    pub title: &'static str,
    /// Its settings in field order.
    pub fields: &'static [Field],
}

/// Declares a settings struct whose fields each carry
/// `#[field("label", "unit", old = "flat_key")]` (and optionally `options = &[…]`) after
/// their doc comment; the struct gets `pub const FIELDS: &[Field]` in field order.
macro_rules! settings_group {
    (
        $(#[$meta:meta])*
        pub struct $name:ident {
            $(
                $(#[doc = $doc:literal])*
                #[field($label:literal, $unit:literal $(, options = $options:expr)? $(, old = $old:literal)?)]
                $(#[$fmeta:meta])*
                pub $field:ident: $ty:ty,
            )*
        }
    ) => {
        $(#[$meta])*
        pub struct $name {
            $(
                $(#[doc = $doc])*
                $(#[$fmeta])*
                pub $field: $ty,
            )*
        }

        impl $name {
            /// The words of every field, in field order.
            pub const FIELDS: &'static [$crate::maneuver::settings::Field] = &[
                $(
                    $crate::maneuver::settings::Field {
                        name: stringify!($field),
                        label: $label,
                        unit: $unit,
                        help: &[$($doc),*],
                        options: settings_group!(@options $($options)?),
                        old: settings_group!(@old $($old)?),
                    },
                )*
            ];
        }
    };
    (@options) => { &[] };
    (@options $options:expr) => { $options };
    (@old) => { "" };
    (@old $old:literal) => { $old };
}

pub(crate) use settings_group;
