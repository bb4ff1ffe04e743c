{ sensors: encoder counts -> joint angles and speeds (firmware/sensors.py, the backward
  difference over one period).

  The 16-bit counters wrap; the difference of two readings modulo 2^16 is exact while a
  joint moves less than 2^15 counts in a sample.  A 32-bit count accumulates the
  differences, from the first reading (the counters count from home at power-up). }
unit sensors;

interface

uses reals, params;

var
  theta1, theta2: real;     { joint angles (rad) }
  omega1, omega2: real;     { their speeds (rad/s) }

procedure read_sensors;

implementation

uses board;

var
  previous: array[1..2] of word;       { the last readings }
  position: array[1..2] of longint;    { counts from home }
  powered: boolean;                    { false until the first sample }

procedure joint(j: integer; var theta, omega: real);
var
  count: word;
  step: longint;
begin
  count := encoder(j);
  if not powered then
  begin
    previous[j] := count;
    position[j] := smallint(count)
  end;
  step := smallint(word(count - previous[j]));
  previous[j] := count;
  position[j] := position[j] + step;
  theta := itor(position[j]) * rad_per_count + home[j];
  omega := itor(step) * speed_scale
end;

procedure read_sensors;
begin
  joint(1, theta1, omega1);
  joint(2, theta2, omega2);
  powered := true
end;

end.
