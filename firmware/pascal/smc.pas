{ smc: one timer interrupt of the controller, the paper's Pascal program's step
  (firmware/step.py): sensors -> trajectory -> errors -> regressor -> switching -> law ->
  output, one procedure per block.  The board support package (emulator/rom/bsp) calls
  timer_handler on every tick and board_init once at reset. }
unit smc;

interface

procedure timer_handler; cdecl;
procedure board_init; cdecl;

implementation

uses reals, sensors, trajectory, errors, regressor, switching, law, output;

procedure timer_handler; cdecl; public name 'timer_handler';
begin
  read_sensors;
  desired;
  tracking_errors;
  compute_regressor;
  switching_functions;
  control_law;
  write_outputs
end;

procedure board_init; cdecl; public name 'board_init';
begin
  init_reals
end;

end.
