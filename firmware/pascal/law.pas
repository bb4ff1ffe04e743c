{ law: the control torque u = -Phi psi - Kd s, Kd = sigma_d I (Eq. 10), and the amplifier
  input v_i = h3_i u_i + h2_i theta_i' (Eqs. 43-45). }
unit law;

interface

uses reals, params, sensors, errors, regressor, switching;

var
  u1, u2: real;       { joint torques (N m) }
  v1, v2: real;       { amplifier inputs (V) }

procedure control_law;

implementation

procedure control_law;
begin
  u1 := -(phi11 * psi[1] + phi12 * psi[2] + phi13 * psi[3]) - sigma_d * s1;
  u2 := -(phi12 * psi[2] + phi23 * psi[3]) - sigma_d * s2;
  v1 := h3[1] * u1 + h2[1] * omega1;
  v2 := h3[2] * u2 + h2[2] * omega2
end;

end.
