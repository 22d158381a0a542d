"""The plant's blocks, one module each, named after the paper's diagram (Fig. 1).

=================  ==========================================================
module             block
=================  ==========================================================
``engine``         Diesel engine: torque, fuel, intake, combustion, exhaust
``omm``            oxygen mixing manifold (with the ROCM)
``separator``      exhaust spray cooler, water condenser and separator (WC/WS)
``bypass``         by-pass node and recirculation pipe WS -> OMM
``compressor``     two-stage liquefaction-loop compressor (LLC)
``motor``          its variable-speed electric motor (M)
``post_cooler``    post-compression water cooler and de-hydrating filter
``osh``            O2 superheater and 1st-stage CO2 condenser
``evaporator``     LOX evaporator coil in the CO2 vessel (with VLOX)
``co2_vessel``     CO2 condenser and storage vessel (SC)
``lox_vessel``     liquid oxygen vessel (SO)
``valves``         OCV, VI (and the on/off VLOX)
``heat_leaks``     heat leaks into the cryogenic vessels
``controllers``    the five control loops
=================  ==========================================================
"""
