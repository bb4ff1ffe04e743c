{ output: drive voltage -> the nearest 12-bit offset-binary D/A code, saturated
  (firmware/output.py: the conversion truncates, so 1/2 is added before it). }
unit output;

interface

uses reals, params, law;

var
  dac: array[1..2] of longint;     { the codes written }

procedure write_outputs;

implementation

uses board;

function dac_code(volts: real): longint;
var
  code: longint;
begin
  code := rtoi(volts * codes_per_volt + dac_bias);
  if code < 0 then code := 0
  else if code > DAC_MAX then code := DAC_MAX;
  dac_code := code
end;

procedure write_outputs;
begin
  dac[1] := dac_code(v1);
  dac[2] := dac_code(v2);
  write_dac(1, dac[1]);
  write_dac(2, dac[2])
end;

end.
