<?xml version='1.0' encoding='UTF-8'?>
<!-- eaxle bags in PlotJuggler: File > Load layout, then load the bag's .mcap (or its metadata.yaml) -->
<root>
 <tabbed_widget parent="main_window" name="Main Window">
  <Tab tab_name="control" containers="1">
   <Container>
    <DockSplitter orientation="-" sizes="0.333333;0.333333;0.333333" count="3">
     <DockArea name="yaw rate r vs reference [rad/s]">
      <plot style="Lines" mode="TimeSeries" flip_x="false" flip_y="false">
       <range top="1" bottom="0" left="0" right="1" />
       <limitY />
       <curve name="/eaxle/vehicle_state/yaw_rate" color="#1f77b4" />
       <curve name="/eaxle/tv_status/yaw_rate_ref" color="#d62728" />
       <curve name="/eaxle/tv_status/yaw_rate_ref_linear" color="#1ac938" />
      </plot>
     </DockArea>
     <DockArea name="ΔT_w vs feasible bounds [N·m]">
      <plot style="Lines" mode="TimeSeries" flip_x="false" flip_y="false">
       <range top="1" bottom="0" left="0" right="1" />
       <limitY />
       <curve name="/eaxle/tv_status/delta_tw_request" color="#1f77b4" />
       <curve name="/eaxle/tv_status/delta_tw_allocated" color="#d62728" />
       <curve name="/eaxle/tv_status/delta_tw_max_mode1" color="#1ac938" />
       <curve name="-delta_tw_max_mode1" color="#ff7f0e" />
       <curve name="/eaxle/tv_status/delta_tw_max_mode2a" color="#9467bd" />
       <curve name="-delta_tw_max_mode2a" color="#17becf" />
      </plot>
     </DockArea>
     <DockArea name="mode and clutch timeline">
      <plot style="Lines" mode="TimeSeries" flip_x="false" flip_y="false">
       <range top="1" bottom="0" left="0" right="1" />
       <limitY />
       <curve name="/eaxle/mode/mode" color="#1f77b4" />
       <curve name="/eaxle/mode/active_clutch" color="#d62728" />
       <curve name="/eaxle/mode/clutch_state" color="#1ac938" />
       <curve name="/eaxle/axle_state/mode" color="#ff7f0e" />
       <curve name="/eaxle/axle_state/clutch_locked_c1" color="#9467bd" />
       <curve name="/eaxle/axle_state/clutch_locked_c2" color="#17becf" />
       <curve name="/eaxle/tv_status/saturated" color="#bcbd22" />
      </plot>
     </DockArea>
    </DockSplitter>
   </Container>
  </Tab>
  <Tab tab_name="torques" containers="1">
   <Container>
    <DockSplitter orientation="-" sizes="0.333333;0.333333;0.333333" count="3">
     <DockArea name="wheel torques [N·m]">
      <plot style="Lines" mode="TimeSeries" flip_x="false" flip_y="false">
       <range top="1" bottom="0" left="0" right="1" />
       <limitY />
       <curve name="/eaxle/axle_state/wheel_torque_left" color="#1f77b4" />
       <curve name="/eaxle/axle_state/wheel_torque_right" color="#d62728" />
       <curve name="/eaxle/axle_state/shaft_torque_left" color="#1ac938" />
       <curve name="/eaxle/axle_state/shaft_torque_right" color="#ff7f0e" />
      </plot>
     </DockArea>
     <DockArea name="motor torques: realized, commanded, envelope [N·m]">
      <plot style="Lines" mode="TimeSeries" flip_x="false" flip_y="false">
       <range top="1" bottom="0" left="0" right="1" />
       <limitY />
       <curve name="/eaxle/axle_state/motor_torque_left" color="#1f77b4" />
       <curve name="/eaxle/axle_state/motor_torque_right" color="#d62728" />
       <curve name="/eaxle/axle_cmd/motor_torque_left" color="#1ac938" />
       <curve name="/eaxle/axle_cmd/motor_torque_right" color="#ff7f0e" />
       <curve name="/eaxle/axle_state/motor_torque_limit_left" color="#9467bd" />
       <curve name="/eaxle/axle_state/motor_torque_limit_right" color="#17becf" />
      </plot>
     </DockArea>
     <DockArea name="clutch slip speed [rad/s], torque [N·m], pack temperature [°C]">
      <plot style="Lines" mode="TimeSeries" flip_x="false" flip_y="false">
       <range top="1" bottom="0" left="0" right="1" />
       <limitY />
       <curve name="/eaxle/axle_state/clutch_slip_speed_c1" color="#1f77b4" />
       <curve name="/eaxle/axle_state/clutch_slip_speed_c2" color="#d62728" />
       <curve name="/eaxle/axle_state/clutch_torque_c1" color="#1ac938" />
       <curve name="/eaxle/axle_state/clutch_torque_c2" color="#ff7f0e" />
       <curve name="/eaxle/axle_cmd/clutch_torque_c1" color="#9467bd" />
       <curve name="/eaxle/axle_cmd/clutch_torque_c2" color="#17becf" />
       <curve name="/eaxle/axle_state/clutch_temperature_c1" color="#8c564b" />
       <curve name="/eaxle/axle_state/clutch_temperature_c2" color="#e377c2" />
      </plot>
     </DockArea>
    </DockSplitter>
   </Container>
  </Tab>
  <Tab tab_name="CAN health" containers="1">
   <Container>
    <DockSplitter orientation="-" sizes="0.333333;0.333333;0.333333" count="3">
     <DockArea name="bus errors and safe setpoints">
      <plot style="Lines" mode="TimeSeries" flip_x="false" flip_y="false">
       <range top="1" bottom="0" left="0" right="1" />
       <limitY />
       <curve name="/diagnostics/eaxle_can/eaxle_can/bus/tx_errors" color="#1f77b4" />
       <curve name="/diagnostics/eaxle_can/eaxle_can/bus/rx_errors" color="#d62728" />
       <curve name="/diagnostics/eaxle_can/eaxle_can/bus/error_frames" color="#1ac938" />
       <curve name="/diagnostics/eaxle_can/eaxle_can/bus/safe_setpoints" color="#ff7f0e" />
       <curve name="/diagnostics/eaxle_can/eaxle_can/bus/wrong_crc" color="#9467bd" />
       <curve name="/diagnostics/eaxle_can/eaxle_can/bus/wrong_sequence" color="#17becf" />
      </plot>
     </DockArea>
     <DockArea name="feedback frames lost and timed out">
      <plot style="Lines" mode="TimeSeries" flip_x="false" flip_y="false">
       <range top="1" bottom="0" left="0" right="1" />
       <limitY />
       <curve name="/diagnostics/eaxle_can/eaxle_can/frame/MotorActual1Left/lost" color="#1f77b4" />
       <curve name="/diagnostics/eaxle_can/eaxle_can/frame/MotorActual1Right/lost" color="#d62728" />
       <curve name="/diagnostics/eaxle_can/eaxle_can/frame/ClutchStatusC1/lost" color="#1ac938" />
       <curve name="/diagnostics/eaxle_can/eaxle_can/frame/MotorActual1Left/timeouts" color="#ff7f0e" />
       <curve name="/diagnostics/eaxle_can/eaxle_can/frame/MotorActual1Right/timeouts" color="#9467bd" />
       <curve name="/diagnostics/eaxle_can/eaxle_can/frame/ClutchStatusC1/timeouts" color="#17becf" />
      </plot>
     </DockArea>
     <DockArea name="CAN feedback vs plant motor torque [N·m]">
      <plot style="Lines" mode="TimeSeries" flip_x="false" flip_y="false">
       <range top="1" bottom="0" left="0" right="1" />
       <limitY />
       <curve name="/eaxle/can/feedback/motor_torque_left" color="#1f77b4" />
       <curve name="/eaxle/axle_state/motor_torque_left" color="#d62728" />
       <curve name="/eaxle/can/feedback/motor_torque_right" color="#1ac938" />
       <curve name="/eaxle/axle_state/motor_torque_right" color="#ff7f0e" />
      </plot>
     </DockArea>
    </DockSplitter>
   </Container>
  </Tab>
  <currentTabIndex index="0" />
 </tabbed_widget>
 <use_relative_time_offset enabled="1" />
 <Plugins>
  <plugin ID="DataLoad MCAP" />
  <plugin ID="DataLoad ROS2 bags" />
  <plugin ID="ROS2 Topic Subscriber" />
 </Plugins>
 <previouslyLoaded_Datafiles />
 <customMathEquations>
  <snippet name="-delta_tw_max_mode1">
   <global />
   <function>return -value</function>
   <linked_source>/eaxle/tv_status/delta_tw_max_mode1</linked_source>
  </snippet>
  <snippet name="-delta_tw_max_mode2a">
   <global />
   <function>return -value</function>
   <linked_source>/eaxle/tv_status/delta_tw_max_mode2a</linked_source>
  </snippet>
 </customMathEquations>
 <snippets />
</root>
