//! The DEFAULT-aero parameter sets shipped with gggv (copied verbatim from upstream,
//! Apache-2.0, see `crate/data/ocd/NOTICE.md`).

/// Built-in parameter sets: (name, source file name, file text).
pub(crate) const BUILTINS: &[(&str, &str, &str)] = &[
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
pub const BUILTIN_NAMES: [&str; BUILTINS.len()] = {
    let mut names = [""; BUILTINS.len()];
    let mut i = 0;
    while i < names.len() {
        names[i] = BUILTINS[i].0;
        i += 1;
    }
    names
};
