title: Table I — system values (Wessman 1972, NPS thesis; project reading in shared/reference/steering-gear.md)
source: E. E. Wessman, Analysis and Simulation of a Submarine Steering Control System, NPS, June 1972, Table I
parameters:
  A:             {value: 80,        unit: in^2,        description: "actuator piston area"}
  C_D:           {value: 0.05,      unit: "1",         description: "coefficient of friction of the stock bearing"}
  db:            {value: 0.05,      unit: "1",         description: "valve dead band, fraction of z_max"}
  I:             {value: 9100,      unit: in-lbf-s^2,  description: "polar moment of inertia of the rudder (θ̈ in deg/s², eq. 8)"}
  K1:            {value: 0.6,       description: "amplifier gain coefficient"}
  K2:            {value: 110,       description: "flapper centering spring rate"}
  K3:            {value: 5.0,       description: "wand spring rate (spool feedback to the flapper)"}
  K4:            {value: 375,       description: "pilot stage valve flow coefficient"}
  K5:            {value: 7.20,      description: "main stage valve flow coefficient"}
  K6:            {value: 0.015,     description: "system hydraulic resilience coefficient"}
  K7:            {value: 1.5,       description: "hydrodynamic load torque coefficient (linear)"}
  K8:            {value: 2.5,       description: "hydrodynamic load torque coefficient (quadratic)"}
  K9:            {value: 30000,     description: "lift coefficient"}
  K10:           {value: 150000,    unit: in-lbf,      description: "seal friction coefficient"}
  K11:           {value: 3000,      description: "drag coefficient"}
  K12:           {value: 800000,    description: "mechanical resilience coefficient"}
  L:             {value: 30,        unit: in,          description: "tiller length"}
  p_max:         {value: 6000,      unit: psi,         description: "pressure full scale of the valve equation"}
  P_Lmax:        {value: 3000,      unit: psi,         description: "load pressure full scale"}
  Ps:            {value: 3000,      unit: psi,         description: "supply pressure"}
  Q_max:         {value: 278.86,    unit: in^3/s,      description: "valve flow full scale, K5·z_max·√p_max"}
  R:             {value: 18,        unit: in,          description: "stock bearing radius"}
  T_Fmax:        {value: 1.1661e6,  unit: in-lbf,      description: "friction torque full scale (eq. 10 at θmax, P_Lmax)"}
  T_Hmax:        {value: 3.93e6,    unit: in-lbf,      description: "hydrodynamic torque at θmax and V0"}
  T_Pmax:        {value: 7.2e6,     unit: in-lbf,      description: "pressure torque full scale, L·A·P_Lmax"}
  W:             {value: 25000,     unit: lbm,         description: "rudder weight"}
  x_max:         {value: 0.002,     unit: in,          description: "flapper travel (eq. 1 limit, reading)"}
  y_max:         {value: 17,        unit: in,          description: "ram travel full scale"}
  z_max:         {value: 0.5,       unit: in,          description: "spool travel (stops)"}
  theta_max:     {value: 35,        unit: deg,         description: "rudder travel"}
  theta_dot_max: {value: 10,        unit: deg/s,       description: "full scale of the rudder rate in the machine's scaling (not a design rate: the thesis states none, and the model slews at about 4.5 °/s)"}
  beta:          {value: 1,         unit: "1",         description: "time scale, machine time per problem time"}
  # Readings of the OCR that the project fixed (see the reference page, eq. 9):
  eps_rate:      {value: 0.01,      unit: deg/s,       description: "friction rate threshold ε of eq. 9: pot 24's printed .0010 times θ̇max (reading: the text's “0.2 % of the maximum angular velocity” taken of the gear's real top speed, about 5 °/s)"}
  k_c:           {value: 0.99,      unit: "1",         description: "sliding/static friction ratio T_c/T_s (reading: pots 26/25)"}
  # Derived scale constants that Table II writes as numbers:
  S_b:           {value: K11*theta_max + A*P_Lmax, unit: lbf, description: "3.45·10⁵, full scale of K11|θ| + A|P_L|"}
  S_a:           {value: W + K9*theta_max,        unit: lbf, description: "1.075·10⁶, full scale of W + K9|θ|"}
  S_r:           {value: sqrt(S_a^2 + S_b^2),     unit: lbf, description: "1.129·10⁶, full scale of the bearing load"}
