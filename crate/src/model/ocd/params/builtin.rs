//! The four DEFAULT-aero parameter sets shipped with gggv (copied verbatim from upstream,
//! Apache-2.0, see `crate/data/ocd/NOTICE.md`).

/// Built-in parameter sets: (name, source file name, file text).
pub(crate) const BUILTINS: [(&str, &str, &str); 4] = [
    (
        "ocd-mf52",
        "OCD_Vehicle_WHEEL_TORQUE__PT1__DOUBLE_TRACK__MF52__DEFAULT.json",
        include_str!("../../../../data/ocd/OCD_Vehicle_WHEEL_TORQUE__PT1__DOUBLE_TRACK__MF52__DEFAULT.json"),
    ),
    (
        "ocd-mf-simple",
        "OCD_Vehicle_WHEEL_TORQUE__PT1__DOUBLE_TRACK__MF_SIMPLE__DEFAULT.json",
        include_str!("../../../../data/ocd/OCD_Vehicle_WHEEL_TORQUE__PT1__DOUBLE_TRACK__MF_SIMPLE__DEFAULT.json"),
    ),
    (
        "ocd-mf-simple-extended",
        "OCD_Vehicle_WHEEL_TORQUE__PT1__DOUBLE_TRACK__MF_SIMPLE_EXTENDED__DEFAULT.json",
        include_str!("../../../../data/ocd/OCD_Vehicle_WHEEL_TORQUE__PT1__DOUBLE_TRACK__MF_SIMPLE_EXTENDED__DEFAULT.json"),
    ),
    (
        "ocd-linear",
        "OCD_Vehicle_WHEEL_TORQUE__PT1__DOUBLE_TRACK__LINEAR__DEFAULT.json",
        include_str!("../../../../data/ocd/OCD_Vehicle_WHEEL_TORQUE__PT1__DOUBLE_TRACK__LINEAR__DEFAULT.json"),
    ),
];

/// Names of the built-in parameter sets, for `--model` style selection.
pub const BUILTIN_NAMES: [&str; 4] = [BUILTINS[0].0, BUILTINS[1].0, BUILTINS[2].0, BUILTINS[3].0];
