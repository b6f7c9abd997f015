integration:
  method: Heun
  abs_tol: 1.0e-10
  rel_tol: 1.0e-10
  time_scale: s
  duration: 900.0
  step_size: 1.0
  transient_time: 0.0
  scipy_ode_base: false
  number_of_stages: 2
  intermediate_expressions:
    X1:
      name: X1
      equation:
        lhs: X1
        rhs: X + dX0 * dt + noise + stimulus * dt
        latex: false
      record: false
      conditional: false
  update_expression:
    name: dX
    equation:
      lhs: X_{t+1}
      rhs: (dX0 + dX1) * (dt / 2)
      latex: false
    record: false
    conditional: false
  delayed: true
network:
  parameters:
    conduction_speed:
      name: conduction_speed
      label: v
      value: 3.0
      unit: mm_per_ms
  nodes:
  - id: 0
    label: node_0
    record: true
  number_of_nodes: 1
  distance_unit: mm
  time_unit: ms
