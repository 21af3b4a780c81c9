// What each calibration parameter means, in words: its unit and the equation of the paper
// (../shared/docs/MODEL.md) it comes from. Keys are the dotted names of the calibration
// page's parameters panel (generation.*, torque_split.*, shift_logic.*); the Generate form
// uses the same text for its hints.
export const PARAM_DOCS = {
  'generation.weight_efficiency': ['Fitness weight of engine efficiency (W_η): how much a gear is chosen for the engine\'s efficiency at the operating point.', '—', 'Eq 11: F = W_η·η_E + W_PL·(1 − PL_E/PL_E,max)'],
  'generation.weight_power_loss': ['Fitness weight of engine power loss (W_PL): how much a gear is chosen for a low absolute loss.', '—', 'Eq 11'],
  'generation.app_pct': ['Accelerator-pedal grid of the gear map and shift lines.', '%', '§3 grid'],
  'generation.app_step_pct': ['Step of the accelerator-pedal grid (0…100 %).', '%', '§3 grid'],
  'generation.speed_kph': ['Vehicle-speed grid of the gear map.', 'km/h', '§3 grid'],
  'generation.speed_step_kph': ['Step of the vehicle-speed grid.', 'km/h', '§3 grid'],
  'generation.speed_max_kph': ['Highest speed of the grid.', 'km/h', '§3 grid'],
  'generation.hysteresis_kph': ['How far below its upshift line a downshift line lies: a margin against hunting.', 'km/h', '§3 shift lines'],
  'generation.soc_pct': ['The SOC layers of a 3-D schedule: one gear map and set of shift lines per layer; left out, 5, 3 and 1 % either side of the SOC target and the target itself.', '%', '§3 SOC-dependent'],
  'generation.soc_target_pct': ['The SOC the schedule steers the battery towards (the layer equal to the 2-D schedule).', '%', '§3 SOC-dependent'],
  'generation.current_saturation_a': ['The largest battery current the schedule commits the motor to, far from the SOC target (I_sat).', 'A', 'I_min(d) = I_sat·tanh(d/σ)'],
  'generation.soc_sigma_pct': ['How quickly the committed current approaches I_sat as SOC leaves the target (σ, the sigmoid\'s width).', '% SOC', 'I_min(d) = I_sat·tanh(d/σ)'],
  'torque_split.strategy': ['How the torque is split between engine and motor each step: the paper\'s cost function or ECMS.', '—', 'Eq 3–9 / Eq 1–2'],
  'torque_split.soc_target_pct': ['The SOC the torque split sustains.', '%', 'Eq 8'],
  'torque_split.motor_torque_candidates': ['How many motor torques between the motor\'s limits are tried each step.', 'count', '§4'],
  'torque_split.motor_torque_refinements': ['How many times the spacing of those torques is halved around the best engine-on one (0: the evenly spaced set only).', 'count', '§4'],
  'torque_split.min_engine_state_s': ['Shortest time the engine stays on or off, against chattering.', 's', '§4'],
  'torque_split.cost_function.w1_ev_loss': ['Weight of the electric path\'s power loss (W1·PL_EV).', '—', 'Eq 3, Eq 4'],
  'torque_split.cost_function.w2_ic_loss': ['Weight of the engine\'s loss against its best efficiency (W2·PL_IC).', '—', 'Eq 3, Eq 7'],
  'torque_split.cost_function.w3_charge_sustaining': ['Weight of the charge-sustaining term (W3·CS): cheap charging below target, cheap discharging above.', '—', 'Eq 3, Eq 8'],
  'torque_split.cost_function.w4_transient': ['Weight of the engine-torque transient term (W4·Trns): smooth engine torque.', '—', 'Eq 3, Eq 9'],
  'torque_split.cost_function.cs_k_norm': ['Scale of the SOC deviation in the charge-sustaining term (K_norm).', '1/%', 'Eq 8'],
  'torque_split.cost_function.cs_k_exp': ['Odd exponent of the SOC deviation in the charge-sustaining term (K_exp).', '—', 'Eq 8'],
  'torque_split.cost_function.trns_k_norm_per_nm': ['Scale of the engine-torque change in the transient term (K_norm,T).', '1/N·m', 'Eq 9'],
  'torque_split.cost_function.trns_k_sat_nm': ['Largest engine-torque change the transient term counts (K_sat).', 'N·m', 'Eq 9'],
  'torque_split.cost_function.engine_off_cost': ['Cost added to running with the engine off.', '—', '§4'],
  'torque_split.ecms.equivalence_factor': ['Equivalence factor s: how much a joule from the battery counts as fuel.', '—', 'Eq 1: ṁ_eqv = ṁ_f + s/Q_LHV·P_batt·p(SOC)'],
  'torque_split.ecms.soc_min_pct': ['Lower edge of the SOC window the ECMS penalty p(SOC) is centred in.', '%', 'Eq 2'],
  'torque_split.ecms.soc_max_pct': ['Upper edge of the SOC window the ECMS penalty p(SOC) is centred in.', '%', 'Eq 2'],
  'torque_split.ecms.penalty_exponent': ['Exponent a of the SOC penalty p(SOC).', '—', 'Eq 2'],
  'torque_split.adaptive_ecms.equivalence_factor': ['s0: the equivalence factor at the SOC reference, around which the feedback moves s(t).', '—', 'ṁ_eqv = ṁ_f + s(t)/Q_LHV·P_batt'],
  'torque_split.adaptive_ecms.kp_per_pct': ['K_p: how much s rises per % SOC below the reference (falls above it).', '1/% SOC', 's(t) = s0 + K_p·e + K_o·dz(e) + K_3·e³ + K_i·∫e'],
  'torque_split.adaptive_ecms.kp_outside_band_per_pct': ['K_o: extra feedback on the part of the SOC error beyond the band ±b: inside it the factor stays near s0, outside it the SOC is pulled back hard.', '1/% SOC', 's(t) = s0 + K_p·e + K_o·dz(e) + K_3·e³ + K_i·∫e, dz(e) = sign(e)·max(0, |e| − b)'],
  'torque_split.adaptive_ecms.feedback_band_pct': ['b: the band around the SOC reference within which only K_p (not K_o) acts.', '% SOC', 'dz(e) = sign(e)·max(0, |e| − b)'],
  'torque_split.adaptive_ecms.k3_per_pct3': ['K_3: the cubic term, acting mostly far from the reference (a start at 30 or 40 %).', '1/(% SOC)³', 's(t) = s0 + K_p·e + K_o·dz(e) + K_3·e³ + K_i·∫e'],
  'torque_split.adaptive_ecms.ki_per_pct_s': ['K_i: the integral of the SOC error, which finds the factor that sustains charge on the cycle being driven.', '1/(% SOC·s)', 's(t) = s0 + K_p·e + K_o·dz(e) + K_3·e³ + K_i·∫e'],
  'torque_split.adaptive_ecms.s_min': ['Lowest equivalence factor the feedback may reach.', '—', 'clamp of s(t)'],
  'torque_split.adaptive_ecms.s_max': ['Highest equivalence factor the feedback may reach.', '—', 'clamp of s(t)'],
  'torque_split.adaptive_ecms.start_threshold_gps': ['A stopped engine starts only when running is cheaper by this much equivalent fuel.', 'g/s', 'on/off rule'],
  'torque_split.adaptive_ecms.stop_threshold_gps': ['A running engine stops only when motor-only is cheaper by this much equivalent fuel.', 'g/s', 'on/off rule'],
  'torque_split.adaptive_ecms.min_engine_on_s': ['Least time the engine runs after a start (driveability: no engine-on event shorter).', 's', 'on/off dwell'],
  'torque_split.adaptive_ecms.min_engine_off_s': ['Least time the engine stays off after a stop.', 's', 'on/off dwell'],
  'torque_split.adaptive_ecms.kinetic_energy_share': ['w_kin: share of the kinetic energy expected back through regeneration; the SOC reference is lowered by it at speed.', '—', 'SOC_ref = SOC_target − w_kin·½·m·v²/(Q·V)'],
  'torque_split.adaptive_ecms.integral_band_pct': ['The integral runs only while the SOC error is within this band (anti-windup).', '% SOC', '∫e anti-windup'],
  'torque_split.adaptive_ecms.shift_gate_margin_gps': ['Shift gate (absent: none): in traction a schedule shift is taken only when the decision in the new gear costs this much less equivalent fuel at s0 than in the current gear; otherwise the gear is held.', 'g/s', 'ṁ_f + s0/Q_LHV·OCV·I, both gears'],
  'generation.shaping.enabled': ['Driveability shaping of the generated lines after Eq 12 (off: the unshaped schedule; the raw Eq-12 map is kept either way).', '—', '§3 shift lines, shaping'],
  'generation.shaping.monotone_in_app': ['Upshift and downshift lines never fall as the pedal rises: more pedal, later upshift.', '—', 'shaping'],
  'generation.shaping.ordered_pairs': ['Each pair\'s line lies at or below the next pair\'s (UP_k ≤ UP_k+1, DN_k ≤ DN_k+1).', '—', 'shaping'],
  'generation.shaping.min_gap_kph': ['Least distance between the upshift and downshift line of each pair (UP_k − DN_k).', 'km/h', 'shaping; MODEL.md\'s 5 km/h hysteresis'],
  'generation.shaping.max_island_cells': ['Islands of one gear of at most this many gear-map cells are removed (0 keeps them).', 'cells', 'shaping'],
  'shift_logic.min_time_in_gear_s': ['Shortest time between two shifts at run time.', 's', '§3 shift logic'],
  'shift_logic.kickdown_horizon_s': ['The kickdown counts on the battery discharge it could sustain for this long when it asks whether a gear can deliver the demand.', 's', '§3 shift logic, kickdown'],
  'shift_logic.upshift_torque_reserve': ['An upshift under traction needs the next gear to deliver the demand with this margin to spare.', 'fraction', '§3 shift logic'],
  'shift_logic.first_gear_at_standstill': ['At standstill the gear drops to 1st at once, whatever the time since the last shift (off: one gear per decision, as MODEL.md §3). hevcal calibrate switches it on where that is better.', '—', '§3 shift logic; not in MODEL.md'],
};

// [words, unit, equation] of a dotted parameter name, or null.
export function paramDoc(name) {
  return PARAM_DOCS[name] || null;
}

// A form hint for the control named `name` ("params.x" is generation.x): the short hint,
// then what the parameter does and its equation.
export function formHint(name, short) {
  const doc = paramDoc(name.replace(/^params\./, 'generation.'));
  if (!doc) return short;
  return [short, `${doc[0]} (${doc[2]})`].filter(Boolean).join(' — ');
}
