//! Scenarios S0, S1 and S2 of the OCD spec §10 against the compiled-upstream reference values.
//!
//! Tolerance: 1e-9 relative, or 1e-12 absolute where the value is ~0.

use gggv::model::ocd::scenario::start_s1;
use gggv::model::ocd::state::*;
use gggv::model::ocd::OcdModel;
use gggv::model::{InitialState, VehicleModel};

const H: f64 = 0.0008;

/// What is compared: a state by index, or a stage-6 output.
#[derive(Clone, Copy, Debug)]
enum Q {
    S(usize),
    Ax,
    Ay,
    Fz(usize),
    FxTire(usize),
    FyTire(usize),
    WheelSpeed(usize),
}

fn value(m: &OcdModel, q: Q) -> f64 {
    let r = m.report();
    match q {
        Q::S(i) => m.state()[i],
        Q::Ax => m.outputs().a_x_mps2,
        Q::Ay => m.outputs().a_y_mps2,
        Q::Fz(i) => r.dynamics.fz_n[i],
        Q::FxTire(i) => r.dynamics.fx_tire_n[i],
        Q::FyTire(i) => r.dynamics.fy_tire_n[i],
        Q::WheelSpeed(i) => r.wheel_speed_radps[i],
    }
}

/// Relative error of `got` against `want`, and whether it passes.
fn compare(got: f64, want: f64) -> (f64, bool) {
    let abs = (got - want).abs();
    let rel = if want != 0.0 { abs / want.abs() } else { abs };
    (rel, rel <= 1e-9 || abs <= 1e-12)
}

/// The built-in `name` at the S1/S2 start ([`start_s1`]).
fn start(name: &str, torque_rear: f64, steer: f64) -> OcdModel {
    let mut m = OcdModel::builtin(name).unwrap();
    start_s1(&mut m, torque_rear, steer);
    m
}

/// Steps `m` and checks each (step, quantity, value); returns the worst relative error of
/// the values that are not ~0.
fn run(name: &str, m: &mut OcdModel, checks: &[(u32, Q, f64)]) -> f64 {
    let mut worst: f64 = 0.0;
    let mut failures = Vec::new();
    let last = checks.iter().map(|c| c.0).max().unwrap();
    for n in 1..=last {
        m.step(H);
        for &(step, q, want) in checks.iter().filter(|c| c.0 == n) {
            let got = value(m, q);
            let (rel, ok) = compare(got, want);
            if want.abs() > 1e-9 {
                worst = worst.max(rel);
            }
            if !ok {
                failures.push(format!(
                    "step {step} {q:?}: got {got:e}, want {want:e}, rel {rel:.2e}"
                ));
            }
        }
    }
    eprintln!("{name}: worst relative error {worst:.2e}");
    assert!(failures.is_empty(), "{name}:\n{}", failures.join("\n"));
    worst
}

#[test]
fn s0_standstill() {
    let mut m = OcdModel::builtin("ocd-mf52").unwrap();
    m.reset(&InitialState {
        v_x_mps: 0.0,
        wheel_speed_radps: [0.0; 4],
    });
    for _ in 0..1250 {
        m.step(H);
    }
    let largest = m.state().iter().fold(0.0_f64, |a, x| a.max(x.abs()));
    eprintln!("S0: largest |state| after 1 s = {largest:e}");
    assert!(largest < 3e-16, "largest |state| = {largest:e}");
    let r = m.report();
    let fz = [
        1809.9450000000006,
        1809.9450000000006,
        // Printed upstream as 2114.0549999999998 (%.17g): the same double.
        2114.055,
        2114.055,
    ];
    for (i, &want) in fz.iter().enumerate() {
        let got = r.dynamics.fz_n[i];
        assert!(compare(got, want).1, "Fz {i}: {got}");
        assert_eq!(r.dynamics.fx_tire_n[i], 0.0);
        assert_eq!(r.dynamics.fy_tire_n[i], 0.0);
    }
    assert_eq!(m.outputs().a_x_mps2, 0.0);
    assert_eq!(m.outputs().a_y_mps2, 0.0);
}

#[test]
fn s1_step_steer_mf52() {
    use Q::*;
    const FL: usize = 0;
    const FR: usize = 1;
    const RL: usize = 2;
    const RR: usize = 3;
    let table: &[(Q, [f64; 4])] = &[
        (
            S(X),
            [0.0159990815553, 2.00252590902, 20.0350842859, 54.4923379215],
        ),
        (
            S(Y),
            [
                5.06689125359e-12,
                0.00745847377694,
                2.5351581003,
                25.377539833,
            ],
        ),
        (
            S(Z),
            [
                -1.31650152389e-07,
                -0.000853183216404,
                -8.30654335656e-05,
                -0.000184776701504,
            ],
        ),
        (
            S(PSI),
            [
                1.51894588913e-12,
                0.00706716213025,
                0.272040074438,
                0.895992388208,
            ],
        ),
        (
            S(PHI),
            [
                -1.71001942802e-12,
                0.00354154807082,
                0.00430380660387,
                0.00466403152962,
            ],
        ),
        (
            S(THETA),
            [
                1.36781591318e-07,
                -0.00039216622221,
                -0.000156353010022,
                -0.000173362347786,
            ],
        ),
        (
            S(VX),
            [19.9957671939, 20.0564990666, 20.5229429214, 21.4731939618],
        ),
        (
            S(VY),
            [
                -9.01913579666e-08,
                0.0825563910783,
                0.0424179572064,
                -0.00222050882498,
            ],
        ),
        (
            S(R),
            [
                -1.41479275951e-07,
                0.175345532986,
                0.305859690996,
                0.317733867163,
            ],
        ),
        (
            S(ZW),
            [
                -1.64836649108e-06,
                0.00147596987868,
                0.00174104057012,
                0.00185691266041,
            ],
        ),
        (
            S(KAPPA + RL),
            [
                -0.00462255077701,
                0.00752702865908,
                0.00947454878759,
                0.009786910876,
            ],
        ),
        (
            S(ALPHA + FL),
            [
                1.55802916683e-05,
                0.0195734926169,
                0.0219011157643,
                0.0242842395695,
            ],
        ),
        (
            S(ALPHA + RL),
            [
                -1.46743048696e-11,
                0.00771258691456,
                0.0201448635768,
                0.0221768631153,
            ],
        ),
        (
            S(OMEGA + FL),
            [66.8478916556, 66.3141535704, 67.5292501239, 70.6532880676],
        ),
        (
            S(OMEGA + RL),
            [66.9382130584, 66.8971296622, 68.2853808878, 71.4763192015],
        ),
        (S(DELTA), [0.0004, 0.0389636167649, 0.0499999966239, 0.05]),
        (
            Ax,
            [
                -14.6881948847,
                0.400150966204,
                0.490710605397,
                0.448918559842,
            ],
        ),
        (
            Ay,
            [
                -0.00204691576110,
                4.10848132121,
                6.26529594874,
                6.80025803265,
            ],
        ),
        (
            Fz(FL),
            [1812.60318313, 1440.95236185, 1374.68483664, 1345.71682284],
        ),
        (
            Fz(FR),
            [1812.60158532, 2330.98058916, 2356.77680967, 2410.16061669],
        ),
        (
            Fz(RL),
            [2110.49104562, 1976.23867141, 1764.42473194, 1738.33506522],
        ),
        (
            Fz(RR),
            [2110.49104669, 2585.23213110, 2724.35505648, 2779.05620425],
        ),
        (
            FxTire(RL),
            [-3092.06422685, 428.399901003, 448.843869726, 449.828419807],
        ),
        (
            FxTire(RR),
            [-3092.06422827, 353.881127376, 424.630715344, 423.820080376],
        ),
        (
            FyTire(FL),
            [-29.0205422612, 765.543111107, 808.486367080, 865.821129251],
        ),
        (
            FyTire(FR),
            [29.5114986997, 1378.28677696, 1534.26043007, 1676.53585377],
        ),
        (
            WheelSpeed(FL),
            [65.7633912972, 66.3141448601, 67.5292551392, 70.6532923443],
        ),
    ];
    let steps = [1, 125, 1250, 3750];
    let checks: Vec<(u32, Q, f64)> = table
        .iter()
        .flat_map(|&(q, values)| (0..4).map(move |k| (steps[k], q, values[k])))
        .collect();
    let _ = RR;
    run("S1 MF52", &mut start("ocd-mf52", 150.0, 0.05), &checks);
}

#[test]
fn s1_step_steer_mf_simple() {
    use Q::*;
    let checks = [
        (1250, S(X), 20.0293486375),
        (1250, S(Y), 2.54064353827),
        (1250, S(PSI), 0.277961053845),
        (1250, S(PHI), 0.0044082948177),
        (1250, S(VX), 20.5129542092),
        (1250, S(VY), -0.00478392485018),
        (1250, S(R), 0.313730248677),
        (1250, S(KAPPA + 2), 0.00380774535897),
        (1250, S(OMEGA + 2), 67.8494849107),
        (1250, Ay, 6.41939300551),
        (3750, S(X), 54.1355297038),
        (3750, S(Y), 25.74530384),
        (3750, S(PSI), 0.918995199402),
        (3750, S(PHI), 0.00479450416973),
        (3750, S(VX), 21.4307486499),
        (3750, S(VY), -0.0460076872081),
        (3750, S(R), 0.327089473955),
        (3750, S(KAPPA + 2), 0.00387276863871),
        (3750, S(OMEGA + 2), 70.8920368994),
        (3750, Ay, 6.98939452495),
    ];
    run(
        "S1 MF_SIMPLE",
        &mut start("ocd-mf-simple", 150.0, 0.05),
        &checks,
    );
}

#[test]
fn s1_step_steer_mf_simple_extended() {
    use Q::*;
    let checks = [
        (3750, S(X), 54.0668721854),
        (3750, S(Y), 25.8529190138),
        (3750, S(PSI), 0.922738929082),
        (3750, S(PHI), 0.00481568325091),
        (3750, S(VX), 21.4331658641),
        (3750, S(VY), -0.040085518056),
        (3750, S(R), 0.328466329936),
        (3750, S(KAPPA + 2), 0.0048680734499),
        (3750, S(OMEGA + 2), 70.9670438339),
        (3750, Ay, 7.01980773455),
    ];
    run(
        "S1 MF_SIMPLE_EXTENDED",
        &mut start("ocd-mf-simple-extended", 150.0, 0.05),
        &checks,
    );
}

/// LINEAR diverges (spec §10.3): ω_RL = −736.9 rad/s and z = 1.86 m at step 625, NaN by
/// step 3750.
#[test]
fn s1_step_steer_linear_diverges() {
    let mut m = start("ocd-linear", 150.0, 0.05);
    for _ in 0..625 {
        m.step(H);
    }
    let (omega_rl, z) = (m.state()[OMEGA + 2], m.state()[Z]);
    eprintln!("S1 LINEAR step 625: omega_RL = {omega_rl}, z = {z}");
    assert!((omega_rl - -736.9).abs() < 0.05, "omega_RL = {omega_rl}");
    assert!((z - 1.86).abs() < 0.005, "z = {z}");
    for _ in 625..3750 {
        m.step(H);
    }
    assert!(m.state().iter().any(|x| x.is_nan()), "no NaN at step 3750");
}

#[test]
fn s2_coasting_mf52() {
    use Q::*;
    let table: &[(Q, [f64; 2])] = &[
        (S(X), [19.7402101405, 57.7012106469]),
        (S(VX), [19.482233401, 18.4881839121]),
        (S(Z), [-0.000733815193524, -0.00081338575938]),
        (S(THETA), [-2.6003577132e-05, -4.14636901456e-05]),
        (S(ZW), [-0.00031255696119, -0.000325522697441]),
        (S(KAPPA + 2), [-0.000727298735253, -0.000733547130012]),
        (S(OMEGA), [64.8922922789, 61.5808838439]),
        (S(OMEGA + 2), [64.8930555148, 61.5816071342]),
        (Ax, [-0.510315010246, -0.483768007163]),
        (FyTire(0), [-106.046099824, -106.212502463]),
        (FyTire(1), [106.046099824, 106.212502463]),
        (Fz(0), [1888.08424410, 1891.32568825]),
        (Fz(2), [2185.87284815, 2191.18912821]),
    ];
    let steps = [1250, 3750];
    let checks: Vec<(u32, Q, f64)> = table
        .iter()
        .flat_map(|&(q, values)| (0..2).map(move |k| (steps[k], q, values[k])))
        .collect();
    run("S2 MF52", &mut start("ocd-mf52", 0.0, 0.0), &checks);
}
