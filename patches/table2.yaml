title: Table II — potentiometer expressions and published settings (Figure 4)
source: Wessman 1972, Table II (OCR); ../shared/reference/steering-gear.md §4
tolerance: 0.0005   # half a unit of the fourth decimal: the settings are printed to four places
pots:
  pot1:  {expression: K1*theta_max/(100*K2*x_max), published: 0.9546, role: "order θ0 into the flapper"}
  pot2:  {expression: K1*theta_max/(100*K2*x_max), published: 0.9546, role: "ram feedback y into the flapper"}
  pot3:  {expression: "0.1", published: 0.1, role: "“simulation technique”; here the flapper amplifier's feedback pot (reading)"}
  pot4:  {expression: K4*x_max/(10*z_max*beta), published: 0.1500, role: "flapper into the spool integrator"}
  pot5:  {expression: K3*z_max/(100*K2*x_max), published: 0.1136, role: "spool feedback to the flapper"}
  pot6:  {expression: db, published: 0.05, role: "dead band, upper"}
  pot7:  {expression: db, published: 0.05, role: "dead band, lower"}
  pot8:  {expression: "0.5", published: 0.5, role: "multiple flow gain, linear"}
  pot9:  {expression: "0.5", published: 0.5, role: "multiple flow gain, square"}
  pot10:
    expression: Q_max/(10*P_Lmax*(K6 + A^2/K12))
    published: 0.406
    role: valve flow into integrator 9
    footnote: "wrong as communicated (K6 alone); the corrected expression is this one"
    communicated: {expression: Q_max/(10*K6*P_Lmax), published: 0.6197}
  pot11:
    expression: A*L*theta_dot_max*(pi/180)/(10*P_Lmax*(K6 + A^2/K12))
    published: 0.6060
    role: ram displacement flow into integrator 9 (gain 10)
    footnote: "wrong as communicated (K6 alone, gain 20); the table prints the wrong .4654, the text the corrected .6060"
    communicated: {expression: A*L*theta_dot_max*(pi/180)/(20*K6*P_Lmax), published: 0.4654}
  pot12: {expression: Ps/p_max, published: 0.5000, role: "supply pressure in the valve law"}
  pot13: {expression: P_Lmax/p_max, published: 0.5, role: "load pressure in the valve law"}
  pot14: {expression: A*P_Lmax/(K12*y_max), published: 0.0177, role: "mechanical resilience in y"}
  pot15: {expression: L/(2*y_max), published: 0.8824, role: "tiller geometry in y (two gain-1 inputs)"}
  pot16: {expression: A*P_Lmax/S_b, published: 0.6957, role: "A·|P_L| in the bearing side load"}
  pot17: {expression: K11*theta_max/S_b, published: 0.3044, role: "K11·|θ| in the bearing side load"}
  pot18: {expression: K9*theta_max/S_a, published: 0.9768, role: "K9·|θ| in the bearing load"}
  pot19: {expression: W/S_a, published: 0.0233, role: "rudder weight in the bearing load"}
  pot20: {expression: (S_b/S_r)^2, published: 0.0934, role: "square of the side load (OCR garbled; reading)"}
  pot21: {expression: (S_a/S_r)^2, published: 0.9066, role: "square of the bearing load"}
  pot22: {expression: K10/T_Fmax, published: 0.1286, role: "seal friction"}
  pot23: {expression: C_D*R*S_r/T_Fmax, published: 0.8714, role: "bearing friction"}
  pot24:
    expression: eps_rate/theta_dot_max
    published: 0.0010
    role: friction rate threshold ε
    footnote: "its scaling is not given; the project uses ε = 0.2 % of θ̇max as the text says, so the printed .0010 is unexplained"
  pot25: {expression: T_Fmax/(100*I*theta_dot_max), published: 0.1282, role: "torque into integrator 25"}
  pot26: {expression: k_c*T_Fmax/(100*I*theta_dot_max), published: 0.1269, role: "sliding friction T_c into integrator 25"}
  pot27: {expression: theta_dot_max/theta_max, published: 0.2857, role: "rate into the angle integrator"}
  pot28: {expression: theta_max/200, published: 0.1750, role: "sin–cos generator input range"}
  pot29: {expression: K8/10, published: 0.25, role: "hydrodynamic torque, quadratic"}
  pot30: {expression: K7/10, published: 0.15, role: "hydrodynamic torque, linear"}
  pot31: {expression: T_Hmax/(10*T_Fmax), published: 0.3370, role: "hydrodynamic torque into the torque sum"}
  pot32: {expression: T_Pmax/(10*T_Fmax), published: 0.6175, role: "pressure torque into the torque sum"}
  pot33: {published: 0.1259, role: "viscous damping (Figure 10); 0.1259 from the moving-stream theory, 0.005 and 0.12 tried, 0.00412 the crosshead"}
  pot34: {expression: T_Rmax/(100*I*theta_dot_max), published: 0.000968, role: "still-water rudder drag (Figure 16)"}