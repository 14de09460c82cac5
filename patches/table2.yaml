title: Table II — potentiometer expressions and published settings (Figure 4)
source: Wessman 1972, Table II (OCR, seed lines ~5960–6440) and the text's corrections (~7490–7540); ../shared/reference/steering-gear.md §4
# Each entry's `source:` says where its published number is printed: Table II itself, or the text.
tolerance: 0.0005   # half a unit of the fourth decimal: the settings are printed to four places
pots:
  pot1:  {expression: K1*theta_max/(100*K2*x_max), published: 0.9546, role: "order θ0 into the flapper", source: Table II}
  pot2:  {expression: K1*theta_max/(100*K2*x_max), published: 0.9546, role: "ram feedback y into the flapper", source: Table II}
  pot3:  {expression: "0.1", published: 0.1, role: "“simulation technique”; here the flapper amplifier's feedback pot (reading)", source: Table II}
  pot4:  {expression: K4*x_max/(10*z_max*beta), published: 0.1500, role: "flapper into the spool integrator", source: Table II}
  pot5:  {expression: K3*z_max/(100*K2*x_max), published: 0.1136, role: "spool feedback to the flapper", source: Table II}
  pot6:  {expression: db, published: 0.05, role: "dead band, upper", source: Table II}
  pot7:  {expression: db, published: 0.05, role: "dead band, lower", source: Table II}
  pot8:  {expression: "0.5", published: 0.5, role: "multiple flow gain, linear", source: Table II}
  pot9:  {expression: "0.5", published: 0.5, role: "multiple flow gain, square", source: Table II}
  pot10:
    expression: Q_max/(10*P_Lmax*(K6 + A^2/K12))
    published: 0.406
    source: Table II
    role: valve flow into integrator 9
    footnote: "Table II prints the expression as communicated (K6 alone), footnote 1: “later found to be incorrect”; the corrected expression is the text's, and so is the setting printed beside it (the text: “changed from 0.6197 to 0.4060”)"
    communicated: {expression: Q_max/(10*K6*P_Lmax), published: 0.6197, source: the text}
  pot11:
    expression: A*L*theta_dot_max*(pi/180)/(10*P_Lmax*(K6 + A^2/K12))
    published: 0.6060
    source: the text
    role: ram displacement flow into integrator 9 (gain 10)
    footnote: "Table II prints the expression as communicated (K6 alone, 20 in the denominator for a gain of 20), footnote 2: “later found to be incorrect”; Table II prints .4654, the value as communicated; the text gives the corrected expression and .6060 with a gain of 10"
    communicated: {expression: A*L*theta_dot_max*(pi/180)/(20*K6*P_Lmax), published: 0.4654, source: Table II}
  pot12: {expression: Ps/p_max, published: 0.5000, role: "supply pressure in the valve law", source: Table II}
  pot13: {expression: P_Lmax/p_max, published: 0.5, role: "load pressure in the valve law", source: Table II}
  pot14: {expression: A*P_Lmax/(K12*y_max), published: 0.0177, role: "mechanical resilience in y", source: Table II}
  pot15: {expression: L/(2*y_max), published: 0.8824, role: "tiller geometry in y (two gain-1 inputs)", source: Table II}
  pot16: {expression: A*P_Lmax/S_b, published: 0.6957, role: "A·|P_L| in the bearing side load", source: Table II}
  pot17: {expression: K11*theta_max/S_b, published: 0.3044, role: "K11·|θ| in the bearing side load", source: Table II}
  pot18: {expression: K9*theta_max/S_a, published: 0.9768, role: "K9·|θ| in the bearing load", source: Table II}
  pot19: {expression: W/S_a, published: 0.0233, role: "rudder weight in the bearing load", source: Table II}
  pot20: {expression: (S_b/S_r)^2, published: 0.0934, source: "Table II (the OCR reads 6934: reading)", role: "square of the side load"}
  pot21: {expression: (S_a/S_r)^2, published: 0.9066, role: "square of the bearing load", source: Table II}
  pot22: {expression: K10/T_Fmax, published: 0.1286, role: "seal friction", source: Table II}
  pot23: {expression: C_D*R*S_r/T_Fmax, published: 0.8714, role: "bearing friction", source: Table II}
  pot24:
    expression: eps_rate/theta_dot_max
    published: 0.0010
    source: Table II
    role: "friction rate threshold ε of eq. 9 (ε = 0.01 °/s)"
    footnote: "the OCR garbles the expression (the reference page reads ε/θ̇max); the text puts ε at about 0.2 % of the rudder's maximum angular velocity, which is .0010 of θ̇max if that velocity is the gear's real top speed, about 5 °/s (the reference page, eq. 9)"
  pot25: {expression: T_Fmax/(100*I*theta_dot_max), published: 0.1282, role: "torque into integrator 25", source: Table II}
  pot26: {expression: k_c*T_Fmax/(100*I*theta_dot_max), published: 0.1269, role: "sliding friction T_c into integrator 25", source: Table II}
  pot27: {expression: theta_dot_max/theta_max, published: 0.2857, role: "rate into the angle integrator", source: Table II}
  pot28: {expression: theta_max/200, published: 0.1750, role: "sin–cos generator input range", source: Table II}
  pot29: {expression: K8/10, published: 0.25, role: "hydrodynamic torque, quadratic", source: Table II}
  pot30: {expression: K7/10, published: 0.15, role: "hydrodynamic torque, linear", source: Table II}
  pot31: {expression: T_Hmax/(10*T_Fmax), published: 0.3370, role: "hydrodynamic torque into the torque sum", source: Table II}
  pot32: {expression: T_Pmax/(10*T_Fmax), published: 0.6175, role: "pressure torque into the torque sum", source: Table II}
  pot33: {published: 0.1259, source: "the text (eqs. 35–42; 0.005 and 0.12 tried in Figures 11–12, 0.00412 the crosshead)", role: "viscous damping (Figure 10); 0.1259 from the moving-stream theory"}
  pot34: {expression: T_Rmax/(100*I*theta_dot_max), published: 0.000968, source: "the text (Figure 16)", role: "still-water rudder drag (Figure 16)"}