//! The help text `hipwear help` prints (and `--help`).

/// The help text.
pub const USAGE: &str = "\
hipwear: polyethylene wear and creep of a metal-on-polyethylene hip (Askari & Andersen 2019)

USAGE:
    hipwear simulate [GAIT | --activity GAIT:CYCLES_PER_YEAR...] [--cycles N] [--period T]
                     [--params FILE] [--set NAME=VALUE]... [--json] [--out DIR] [--quiet]
    hipwear sweep NAME=V1,V2,... [NAME=V1,...]... [--set NAME=VALUE]... [--params FILE]
                  [--json] [--out DIR] [--jobs N] [--quiet]
    hipwear describe [--xml | --html]
    hipwear cycle builtin_walking
    hipwear help

simulate   runs a gait (default: the builtin walking cycle, docs/model.md section 9) with the
           paper's implant and prints the summary next to the paper's figures
  GAIT: nothing (the builtin walking cycle), or
  --gait FILE.csv  a CSV table: time[s],hip_force_x[N],hip_force_y[N],hip_force_z[N],
                   hip_flexion[deg],hip_adduction[deg],hip_rotation[deg] (forces in N, kN or
                   %BW, angles in deg or rad, time in s or ms); loads read with the parameters
                   load_convention and load_frame
  --motion FILE.mot --forces FILE.sto
                   an OpenSim inverse-kinematics motion (hip_flexion_r ... or _l by `side`,
                   or a states table's /jointset/hip_r/hip_flexion_r/value ...; inDegrees
                   honoured) and a JointReaction storage
  --force-columns X,Y,Z   force columns (default: the file's one hip joint reaction, or
                   hip_r_on_femur_r_in_femur_r_fx,_fy,_fz where it has several, else of
                   one hip's reactions the one on the femur)
  --force-frame ground|pelvis|femur   their frame (default: from the column names
                   JOINT_on_BODY_in_FRAME_fx, else femur; ground uses the pelvis orientation
                   pelvis_tilt, pelvis_list, pelvis_rotation of the motion)
  --force-on femur|pelvis   the body they act on (default: from the column names, else
                   femur: the pelvis on the femur); an option the names contradict is an error
  --from T0 --to T1  the part of the trial to run, s of the files' own time (default: all
                   the data both files cover)
  --strides auto|N how many strides the span holds: auto (default) finds the heel strikes in
                   the hip load and runs the whole strides inside the span, annualised per
                   stride, with each stride's figures; N takes the span as N equal strides
                   (1: the span is one cycle)
  --lowpass-forces HZ  filter a gait file's forces below HZ first: a zero-lag fourth-order
                   Butterworth (evenly spaced samples); noise above about 200 Hz drives the
                   head's swing in the cup (docs/coupling.md), 30 Hz keeps the hip's loading
  --lowpass-angles HZ  filter a gait file's hip angles below HZ first, with the same filter;
                   noise on the angles adds sliding and cross-shear (docs/studies.md, \"Noise
                   in the motion\"), 6 Hz keeps walking's motion
  --activity GAIT[@T0:T1]:CYCLES_PER_YEAR
                   one activity of a year of service (repeatable, up to 16): GAIT is
                   builtin_walking, FILE.csv or MOTION.mot+FORCES.sto (a states table may be
                   the motion, as .sto; with the force options above), optionally with a
                   window, e.g. --activity builtin_walking:1.2e6 --activity stairs.csv:5e4
                   --activity ik.mot+jr.sto@2.1:6.3:1e6;
                   wear adds up over the activities, creep follows the year's total loaded
                   time and time-weighted mean pressure (docs/coupling.md); the summary has
                   the total and `activities`, one summary per activity
  --cycles N       cycles to simulate (default 1); a file with N > 1 repeats its span as a
                   cycle (it must hold one stride)
  --period T       repeat the file's span with this period, s (at most the span)
  --json           print the summary as one JSON object on stdout, nothing else
  --out DIR        write summary.json, timeseries.csv, maps.csv, maps.vtk and PNG maps
                   (wear, creep, total penetration, mean pressure) into DIR; with years of
                   service also yearly.png, with surface updates the worn surface's maps
  --params FILE    parameters from a TOML (.toml) or JSON (.json) file
  --set NAME=VALUE set one parameter: SI number, or with a unit suffix (45deg, 28mm, 80um,
                   0.5GPa), or an item name for enumerations (wear_law=kang2009); applied
                   after --params; repeatable
  --quiet          no progress bar
  years of service: --set service_years=10 adds the year-by-year figures (the paper's
                   constant geometry); with --set geometry_update_cycles=250000 the cup
                   surface is updated by its wear and creep (docs/multiyear.md)
  grid: --set accuracy=1e-4 asks for figures within 1e-4 (default 1e-3); the grid
                   (mesh_resolution, wear_sample_interval) is chosen from it unless either
                   is set (docs/accuracy.md)
sweep      runs the Cartesian grid of designs on all cores and prints one row per design in
           the layout of the paper's Tables 4 and 5, e.g.
           hipwear sweep head_diameter=22mm,28mm,32mm,36mm radial_clearance=40um,80um
  --json           print a JSON array of summaries, one per design, instead of the table
  --out DIR        also write DIR/sweep.csv and DIR/sweep.json
  --jobs N         worker threads (default: the number of cores)
describe   lists every FMU variable and parameter with causality, unit, default, meaning
  --xml            print the FMU's modelDescription.xml instead (generated from the
                   variable table; see modelDescription/README.md)
  --html           print the FMU's documentation page (documentation/index.html)
cycle      prints a builtin cycle as CSV at 1 ms (time, loads in N, angles in deg)

Exit status: 0 success (warnings possible), 2 bad input (arguments, parameters, files, and
contradictions between options and file contents), 3 a run stopped at a
validity limit (contact_pressure_limit, max_penetration_fraction, a dislocation), 1 another
failed run or an output folder that could not be written after the run (the summary is still
printed). Warnings (pressure above contact_pressure_warning) go to standard error.
";
