<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="hipwear" guid="{a81f0720-f476-5757-5505-aacd1b4b6b18}" description="Wear and creep of a metal-on-polyethylene hip implant (Askari and Andersen 2019)" generationTool="hipwear 0.1.0" version="0.1.0" variableNamingConvention="flat">
  <CoSimulation modelIdentifier="hipwear" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="true" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
  <UnitDefinitions>
    <Unit name="1/yr"/>
    <Unit name="N"/>
    <Unit name="N.m"/>
    <Unit name="Pa"><DisplayUnit name="MPa" factor="1e-6"/></Unit>
    <Unit name="kg"/>
    <Unit name="kg/m3"/>
    <Unit name="m"><DisplayUnit name="mm" factor="1000.0"/></Unit>
    <Unit name="m/s"/>
    <Unit name="m/s2"/>
    <Unit name="m/yr"/>
    <Unit name="m3"/>
    <Unit name="m3/(N.m)"/>
    <Unit name="m3/yr"/>
    <Unit name="rad"><DisplayUnit name="deg" factor="57.29577951308232"/></Unit>
    <Unit name="s"/>
  </UnitDefinitions>
  <TypeDefinitions>
    <SimpleType name="Side"><Enumeration>
      <Item name="right" value="1" description="right hip: inputs used as given"/>
      <Item name="left" value="2" description="left hip: vectors mirrored Z -&gt; -Z in and out, angles unchanged"/>
    </Enumeration></SimpleType>
    <SimpleType name="LoadConvention"><Enumeration>
      <Item name="drive" value="1" description="the load F_f of Eq. 35 pushing the head into the cup"/>
      <Item name="joint_reaction" value="2" description="force of the pelvis on the femur; F_f = -input"/>
    </Enumeration></SimpleType>
    <SimpleType name="LoadFrame"><Enumeration>
      <Item name="pelvis" value="1" description="pelvis frame: X anterior, Y superior, Z lateral"/>
      <Item name="femur" value="2" description="femur frame, rotated into the pelvis frame by the hip angles"/>
    </Enumeration></SimpleType>
    <SimpleType name="InputSource"><Enumeration>
      <Item name="host" value="1" description="inputs set by the host (FMU) or read from a gait file (CLI)"/>
      <Item name="builtin_walking" value="2" description="the builtin walking cycle (docs/model.md section 9)"/>
    </Enumeration></SimpleType>
    <SimpleType name="InitialState"><Enumeration>
      <Item name="equilibrium" value="1" description="static equilibrium under the first load plus gravity, at rest"/>
      <Item name="centred" value="2" description="centred in the cup at rest (the paper's start, impact transient)"/>
    </Enumeration></SimpleType>
    <SimpleType name="WearLaw"><Enumeration>
      <Item name="kang2008" value="1" description="Eq. 32: k = 3.28e-7 ln CS + 1.62e-6 mm^3/(N m)"/>
      <Item name="kang2009" value="2" description="Eq. 33: k = exp(-13.1 + 0.19 ln CS - 0.29 p_mean/MPa) mm^3/(N m)"/>
      <Item name="constant" value="3" description="the constant wear factor constant_wear_factor"/>
    </Enumeration></SimpleType>
    <SimpleType name="SlidingModel"><Enumeration>
      <Item name="kinematic" value="1" description="each element gets the slip of the head surface at that element"/>
      <Item name="contact_path" value="2" description="every element in contact gets the contact centre's slip (Eqs. 24-25)"/>
    </Enumeration></SimpleType>
    <SimpleType name="CrossShearModel"><Enumeration>
      <Item name="element" value="1" description="each element's own CS from its orientation tensor"/>
      <Item name="global" value="2" description="one CS from the contact path for every element (the paper)"/>
    </Enumeration></SimpleType>
  </TypeDefinitions>
  <LogCategories>
    <Category name="logEvents" description="impacts, edge loading and other model events"/>
    <Category name="logStatusWarning" description="calls that return fmi2Warning"/>
    <Category name="logStatusDiscard" description="calls that return fmi2Discard"/>
    <Category name="logStatusError" description="calls that return fmi2Error"/>
    <Category name="logStatusFatal" description="calls that return fmi2Fatal"/>
    <Category name="logAll" description="every message"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="1.1" stepSize="0.001"/>
  <ModelVariables>
    <ScalarVariable name="hip_force_x" valueReference="0" description="hip load, X component, in the frame and convention of load_frame and load_convention" causality="input" variability="continuous">
      <Real unit="N" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="hip_force_y" valueReference="1" description="hip load, Y component" causality="input" variability="continuous">
      <Real unit="N" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="hip_force_z" valueReference="2" description="hip load, Z component" causality="input" variability="continuous">
      <Real unit="N" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="hip_flexion" valueReference="3" description="OpenSim hip_flexion, about pelvis Z (body-fixed Z-X-Y)" causality="input" variability="continuous">
      <Real unit="rad" displayUnit="deg" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="hip_adduction" valueReference="4" description="OpenSim hip_adduction, about the new X" causality="input" variability="continuous">
      <Real unit="rad" displayUnit="deg" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="hip_rotation" valueReference="5" description="OpenSim hip_rotation, about the new Y" causality="input" variability="continuous">
      <Real unit="rad" displayUnit="deg" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="contact_force_x" valueReference="100" description="force of the cup on the head, X" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="contact_force_y" valueReference="101" description="force of the cup on the head, Y" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="contact_force_z" valueReference="102" description="force of the cup on the head, Z" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="contact_force" valueReference="103" description="magnitude of the contact force" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="penetration" valueReference="104" description="delta = e - c (negative when apart)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m" displayUnit="mm"/>
    </ScalarVariable>
    <ScalarVariable name="eccentricity_x" valueReference="105" description="head centre relative to cup centre, X" causality="output" variability="continuous" initial="calculated">
      <Real unit="m" displayUnit="mm"/>
    </ScalarVariable>
    <ScalarVariable name="eccentricity_y" valueReference="106" description="head centre relative to cup centre, Y" causality="output" variability="continuous" initial="calculated">
      <Real unit="m" displayUnit="mm"/>
    </ScalarVariable>
    <ScalarVariable name="eccentricity_z" valueReference="107" description="head centre relative to cup centre, Z" causality="output" variability="continuous" initial="calculated">
      <Real unit="m" displayUnit="mm"/>
    </ScalarVariable>
    <ScalarVariable name="contact_pressure_max" valueReference="108" description="peak contact pressure now" causality="output" variability="continuous" initial="calculated">
      <Real unit="Pa" displayUnit="MPa"/>
    </ScalarVariable>
    <ScalarVariable name="contact_radius" valueReference="109" description="contact patch radius now (Eq. 26)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m" displayUnit="mm"/>
    </ScalarVariable>
    <ScalarVariable name="contact_half_angle" valueReference="110" description="contact half-angle now (Eq. 10)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <ScalarVariable name="sliding_speed" valueReference="111" description="slip speed at the contact centre now" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="friction_moment_x" valueReference="112" description="friction moment on the head, X" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="friction_moment_y" valueReference="113" description="friction moment on the head, Y" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="friction_moment_z" valueReference="114" description="friction moment on the head, Z" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="sliding_distance" valueReference="115" description="contact-path length so far, sum |v_c| dt" causality="output" variability="continuous" initial="calculated">
      <Real unit="m" displayUnit="mm"/>
    </ScalarVariable>
    <ScalarVariable name="wear_depth_max" valueReference="116" description="largest linear wear so far (selected law)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m" displayUnit="mm"/>
    </ScalarVariable>
    <ScalarVariable name="wear_volume" valueReference="117" description="volumetric wear so far (selected law)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m3"/>
    </ScalarVariable>
    <ScalarVariable name="annual_wear_depth" valueReference="118" description="largest linear wear per year of service" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/yr"/>
    </ScalarVariable>
    <ScalarVariable name="annual_wear_volume" valueReference="119" description="volumetric wear per year of service" causality="output" variability="continuous" initial="calculated">
      <Real unit="m3/yr"/>
    </ScalarVariable>
    <ScalarVariable name="annual_creep_depth" valueReference="120" description="largest creep after one year" causality="output" variability="continuous" initial="calculated">
      <Real unit="m" displayUnit="mm"/>
    </ScalarVariable>
    <ScalarVariable name="annual_total_penetration" valueReference="121" description="largest wear plus creep after one year" causality="output" variability="continuous" initial="calculated">
      <Real unit="m" displayUnit="mm"/>
    </ScalarVariable>
    <ScalarVariable name="cross_shear_ratio" valueReference="122" description="global cross-shear ratio so far" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="pmo_angle" valueReference="123" description="principal molecular orientation in the cup frame" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <ScalarVariable name="wear_factor" valueReference="124" description="reported wear factor so far (selected law)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m3/(N.m)"/>
    </ScalarVariable>
    <ScalarVariable name="mean_pressure_max" valueReference="125" description="largest in-contact mean element pressure" causality="output" variability="continuous" initial="calculated">
      <Real unit="Pa" displayUnit="MPa"/>
    </ScalarVariable>
    <ScalarVariable name="in_contact" valueReference="126" description="head in contact now" causality="output" variability="discrete" initial="calculated">
      <Boolean/>
    </ScalarVariable>
    <ScalarVariable name="edge_loading" valueReference="127" description="the patch crossed the cup rim at any time" causality="output" variability="discrete" initial="calculated">
      <Boolean/>
    </ScalarVariable>
    <ScalarVariable name="head_diameter" valueReference="1000" description="femoral head diameter 2 R_h" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="mm" start="0.028"/>
    </ScalarVariable>
    <ScalarVariable name="radial_clearance" valueReference="1001" description="radial clearance c = R_c - R_h" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="mm" start="8e-5"/>
    </ScalarVariable>
    <ScalarVariable name="liner_thickness" valueReference="1002" description="polyethylene liner thickness Gamma (Eq. 8)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="mm" start="0.008"/>
    </ScalarVariable>
    <ScalarVariable name="liner_youngs_modulus" valueReference="1003" description="Young's modulus E of the liner (Eq. 8)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="Pa" displayUnit="MPa" start="500000000.0"/>
    </ScalarVariable>
    <ScalarVariable name="liner_poisson_ratio" valueReference="1004" description="Poisson ratio nu of the liner (Eq. 8)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.4"/>
    </ScalarVariable>
    <ScalarVariable name="head_density" valueReference="1005" description="density of the femoral head (its mass in Eq. 35)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg/m3" start="8330.0"/>
    </ScalarVariable>
    <ScalarVariable name="restitution_coefficient" valueReference="1006" description="coefficient of restitution c_e (Eq. 17)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.7"/>
    </ScalarVariable>
    <ScalarVariable name="reference_impact_speed" valueReference="1007" description="floor of the captured impact speed v_imp (Eq. 20)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s" start="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="friction_coefficient" valueReference="1008" description="Coulomb friction coefficient mu (0 in the paper)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="cup_inclination" valueReference="1009" description="radiographic cup inclination RI" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" displayUnit="deg" start="0.7853981633974483"/>
    </ScalarVariable>
    <ScalarVariable name="cup_anteversion" valueReference="1010" description="radiographic cup anteversion RA" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" displayUnit="deg" start="0.2617993877991494"/>
    </ScalarVariable>
    <ScalarVariable name="cup_opening_angle" valueReference="1011" description="polar extent of the bearing surface about the cup pole" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" displayUnit="deg" start="1.5707963267948966"/>
    </ScalarVariable>
    <ScalarVariable name="side" valueReference="1012" description="which hip: a left hip is mirrored Z -&gt; -Z" causality="parameter" variability="fixed" initial="exact">
      <Enumeration declaredType="Side" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="gravity" valueReference="1013" description="gravitational acceleration along -Y (0: off)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s2" start="9.81"/>
    </ScalarVariable>
    <ScalarVariable name="load_convention" valueReference="1014" description="sign convention of the load input" causality="parameter" variability="fixed" initial="exact">
      <Enumeration declaredType="LoadConvention" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="load_frame" valueReference="1015" description="frame of the load input" causality="parameter" variability="fixed" initial="exact">
      <Enumeration declaredType="LoadFrame" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="body_mass" valueReference="1016" description="body mass (BW = body_mass * 9.81 N for %BW loads)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg" start="85.0"/>
    </ScalarVariable>
    <ScalarVariable name="input_source" valueReference="1017" description="where loads and angles come from" causality="parameter" variability="fixed" initial="exact">
      <Enumeration declaredType="InputSource" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="accuracy" valueReference="1018" description="relative error target of the summary figures; chooses the grid when mesh_resolution and wear_sample_interval are 0" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.001"/>
    </ScalarVariable>
    <ScalarVariable name="mesh_resolution" valueReference="1019" description="mesh resolution rho: polar and azimuthal steps of pi/rho (0: chosen from accuracy)" causality="parameter" variability="fixed" initial="exact">
      <Integer start="0"/>
    </ScalarVariable>
    <ScalarVariable name="wear_sample_interval" valueReference="1020" description="interval between wear samples dt_w (0: chosen from accuracy)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="relative_tolerance" valueReference="1021" description="relative tolerance of the RK 4(5) error control" causality="parameter" variability="fixed" initial="exact">
      <Real start="1e-6"/>
    </ScalarVariable>
    <ScalarVariable name="min_step" valueReference="1022" description="failure threshold of the integration step" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" start="1e-8"/>
    </ScalarVariable>
    <ScalarVariable name="max_step" valueReference="1023" description="largest integration step" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" start="0.001"/>
    </ScalarVariable>
    <ScalarVariable name="initial_state" valueReference="1024" description="how the head starts" causality="parameter" variability="fixed" initial="exact">
      <Enumeration declaredType="InitialState" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="wear_law" valueReference="1025" description="the selected wear factor law" causality="parameter" variability="fixed" initial="exact">
      <Enumeration declaredType="WearLaw" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="constant_wear_factor" valueReference="1026" description="wear factor of the constant law" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m3/(N.m)" start="1.15e-15"/>
    </ScalarVariable>
    <ScalarVariable name="sliding_model" valueReference="1027" description="how sliding distance is attributed to elements" causality="parameter" variability="fixed" initial="exact">
      <Enumeration declaredType="SlidingModel" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="cross_shear_model" valueReference="1028" description="where the cross-shear ratio is evaluated" causality="parameter" variability="fixed" initial="exact">
      <Enumeration declaredType="CrossShearModel" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="cycles_per_year" valueReference="1029" description="gait cycles per year of service" causality="parameter" variability="tunable" initial="exact">
      <Real unit="1/yr" start="1000000.0"/>
    </ScalarVariable>
    <ScalarVariable name="cycle_period" valueReference="1030" description="period of one gait cycle" causality="parameter" variability="tunable" initial="exact">
      <Real unit="s" start="1.1"/>
    </ScalarVariable>
    <ScalarVariable name="service_years" valueReference="1031" description="years of service to predict" causality="parameter" variability="fixed" initial="exact">
      <Integer start="1"/>
    </ScalarVariable>
    <ScalarVariable name="geometry_update_cycles" valueReference="1032" description="largest number of cycles between updates of the cup surface by its wear and creep (0: never, the paper's method; else 1000 to 1e7, CLI only)" causality="parameter" variability="fixed" initial="exact">
      <Integer start="0"/>
    </ScalarVariable>
    <ScalarVariable name="contact_pressure_warning" valueReference="1033" description="peak pressure above which a warning is logged once per episode" causality="parameter" variability="fixed" initial="exact">
      <Real unit="Pa" displayUnit="MPa" start="25000000.0"/>
    </ScalarVariable>
    <ScalarVariable name="contact_pressure_limit" valueReference="1034" description="peak pressure above which a step is discarded" causality="parameter" variability="fixed" initial="exact">
      <Real unit="Pa" displayUnit="MPa" start="60000000.0"/>
    </ScalarVariable>
    <ScalarVariable name="max_penetration_fraction" valueReference="1035" description="largest penetration as a share of the liner thickness" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.25"/>
    </ScalarVariable>
    <ScalarVariable name="dislocation_force_threshold" valueReference="1036" description="contact force below which leaving the cup is no dislocation" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N" start="100.0"/>
    </ScalarVariable>
    <ScalarVariable name="results_dir" valueReference="1037" description="folder for summary.json and maps.csv, written at the end of an FMU run (&quot;&quot;: none)" causality="parameter" variability="fixed" initial="exact">
      <String start=""/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="7"/>
      <Unknown index="8"/>
      <Unknown index="9"/>
      <Unknown index="10"/>
      <Unknown index="11"/>
      <Unknown index="12"/>
      <Unknown index="13"/>
      <Unknown index="14"/>
      <Unknown index="15"/>
      <Unknown index="16"/>
      <Unknown index="17"/>
      <Unknown index="18"/>
      <Unknown index="19"/>
      <Unknown index="20"/>
      <Unknown index="21"/>
      <Unknown index="22"/>
      <Unknown index="23"/>
      <Unknown index="24"/>
      <Unknown index="25"/>
      <Unknown index="26"/>
      <Unknown index="27"/>
      <Unknown index="28"/>
      <Unknown index="29"/>
      <Unknown index="30"/>
      <Unknown index="31"/>
      <Unknown index="32"/>
      <Unknown index="33"/>
      <Unknown index="34"/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="7"/>
      <Unknown index="8"/>
      <Unknown index="9"/>
      <Unknown index="10"/>
      <Unknown index="11"/>
      <Unknown index="12"/>
      <Unknown index="13"/>
      <Unknown index="14"/>
      <Unknown index="15"/>
      <Unknown index="16"/>
      <Unknown index="17"/>
      <Unknown index="18"/>
      <Unknown index="19"/>
      <Unknown index="20"/>
      <Unknown index="21"/>
      <Unknown index="22"/>
      <Unknown index="23"/>
      <Unknown index="24"/>
      <Unknown index="25"/>
      <Unknown index="26"/>
      <Unknown index="27"/>
      <Unknown index="28"/>
      <Unknown index="29"/>
      <Unknown index="30"/>
      <Unknown index="31"/>
      <Unknown index="32"/>
      <Unknown index="33"/>
      <Unknown index="34"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
