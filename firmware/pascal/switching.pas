{ switching: phi = Phi^T s and the smooth switching functions of Eq. 36,
  psi_i = beta_i phi_i / (|phi_i| + delta_i). }
unit switching;

interface

uses reals, params, errors, regressor;

var
  varphi: array[1..3] of real;
  psi: array[1..3] of real;

procedure switching_functions;

implementation

function psi_of(i: integer): real;
begin
  psi_of := beta_hat[i] * varphi[i] / (fabs(varphi[i]) + delta[i])
end;

{ psi written out per parameter, not as a FOR loop: smc68k wcet bounds the loops it can
  count (DBcc) and this one would need a flow fact }
procedure switching_functions;
begin
  varphi[1] := phi11 * s1;
  varphi[2] := phi12 * (s1 + s2);
  varphi[3] := phi13 * s1 + phi23 * s2;
  psi[1] := psi_of(1);
  psi[2] := psi_of(2);
  psi[3] := psi_of(3)
end;

end.
