{ errors: the tracking errors, the reference speed and acceleration (Eq. 5) and the
  sliding variables (Eq. 8), with Lambda = sigma_s I. }
unit errors;

interface

uses reals, params, sensors, trajectory;

var
  e1, e2: real;                  { q~ = q - q_d }
  e1_dot, e2_dot: real;
  qr1_dot, qr2_dot: real;        { q_r' = q_d' - Lambda q~ (Eq. 5) }
  qr1_ddot, qr2_ddot: real;      { q_r'' = q_d'' - Lambda q~' }
  s1, s2: real;                  { s = q~' + Lambda q~ (Eq. 8) }

procedure tracking_errors;

implementation

procedure tracking_errors;
begin
  e1 := theta1 - qd1;
  e2 := theta2 - qd2;
  e1_dot := omega1 - qd1_dot;
  e2_dot := omega2 - qd2_dot;
  qr1_dot := qd1_dot - lambda * e1;
  qr2_dot := qd2_dot - lambda * e2;
  qr1_ddot := qd1_ddot - lambda * e1_dot;
  qr2_ddot := qd2_ddot - lambda * e2_dot;
  s1 := e1_dot + lambda * e1;
  s2 := e2_dot + lambda * e2
end;

end.
