{ regressor: Phi (2 x 3) of the two-link arm (Eq. 45, the misprint in Phi11 corrected;
  firmware/regressor.py), Phi21 = 0 and Phi22 = Phi12, with e = g / l1.  One sine/cosine
  call per function, as the formulas read. }
unit regressor;

interface

uses reals, params, sensors, errors;

var
  phi11, phi12, phi13, phi23: real;

procedure compute_regressor;

implementation

procedure compute_regressor;
var
  c1, s2, c2, c12, e_c12, unused: real;
begin
  sincos(theta1, unused, c1);
  sincos(theta2, s2, unused);
  sincos(theta2, unused, c2);
  sincos(theta1 + theta2, unused, c12);
  e_c12 := e_grav * c12;
  phi11 := qr1_ddot + e_grav * c1;
  phi12 := qr1_ddot + qr2_ddot;
  phi13 := (qr1_ddot + qr1_ddot + qr2_ddot) * c2
           - (omega2 * qr1_dot + (omega1 + omega2) * qr2_dot) * s2 + e_c12;
  phi23 := omega1 * qr1_dot * s2 + qr1_ddot * c2 + e_c12
end;

end.
