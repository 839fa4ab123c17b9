# A user-defined rover concept: four wheels on two side rockers linked by a differential.
# Load it with `rot rover show --rover scenarios/rovers/four_wheel_rocker.yaml`.
# The URDF template four_wheel_rocker.urdf.in uses ${...} arithmetic of the names below.
name: four_wheel_rocker
description: four-wheel skid-steer rover, one walking-beam rocker per side, rockers linked by a differential
urdf_template: four_wheel_rocker.urdf.in

parameters:
  - {name: wheelbase, nominal: 1.2, low: 0.8, high: 1.6, unit: m,
     description: rear to front wheel axle (the rocker length)}
  - {name: vehicle_track, nominal: 0.9, low: 0.6, high: 1.2, unit: m,
     description: left to right wheel centre}
  - {name: wheel_radius, nominal: 0.15, low: 0.1, high: 0.2, unit: m,
     description: wheel outer radius}
  - {name: wheel_width, nominal: 0.12, low: 0.08, high: 0.16, unit: m,
     description: wheel width along its axle}
  - {name: leg_length, nominal: 0.25, low: 0.2, high: 0.35, unit: m,
     description: wheel axis up to the rocker beam}

# Masses and inertias of the primitives [kg, kg m^2]; aluminium 2700 kg/m^3.
derived:
  # pivot tube 0.05 x 0.05 m under the body, with the 1.82 kg differential at its centre
  tube_length: vehicle_track - 0.03
  tube_mass: 2700 * 0.05 * 0.05 * tube_length + 1.82
  tube_ixx: 2700 * 0.05 * 0.05 * tube_length / 12 * (tube_length ** 2 + 0.05 ** 2)
  tube_iyy: 2700 * 0.05 * 0.05 * tube_length / 12 * (2 * 0.05 ** 2)
  # rocker: filled beam, 0.03 m wide, 0.04 m deep, 2.61 kg of cables/electronics at the pivot
  rocker_beam: 2700 * wheelbase * 0.03 * 0.04
  rocker_mass: rocker_beam + 2.61
  rocker_ixx: rocker_beam / 12 * (0.03 ** 2 + 0.04 ** 2)
  rocker_iyy: rocker_beam / 12 * (wheelbase ** 2 + 0.04 ** 2)
  rocker_izz: rocker_beam / 12 * (wheelbase ** 2 + 0.03 ** 2)
  # leg: 0.03 x 0.03 m bar on the inner side of the wheel, 2.6 kg drive actuator at the hub
  leg_offset: wheel_width / 2 + 0.035
  leg_bar: 2700 * 0.03 * 0.03 * leg_length
  leg_mass: leg_bar + 2.6
  leg_com_y: leg_bar * leg_offset / leg_mass
  leg_com_z: (leg_bar * leg_length / 2 + 2.6 * leg_length) / leg_mass
  leg_mu: leg_bar * 2.6 / leg_mass
  leg_ixx: leg_bar / 12 * (0.03 ** 2 + leg_length ** 2) + leg_mu * (leg_offset ** 2 + leg_length ** 2 / 4)
  leg_iyy: leg_bar / 12 * (0.03 ** 2 + leg_length ** 2) + leg_mu * leg_length ** 2 / 4
  leg_izz: leg_bar / 12 * (2 * 0.03 ** 2) + leg_mu * leg_offset ** 2
  leg_iyz: leg_mu * leg_offset * leg_length / 2
  # wheel: aluminium hollow cylinder, 5 mm wall
  wheel_inner: wheel_radius - 0.005
  wheel_mass: 2700 * pi * (wheel_radius ** 2 - wheel_inner ** 2) * wheel_width
  wheel_axial: wheel_mass / 2 * (wheel_radius ** 2 + wheel_inner ** 2)
  wheel_across: wheel_mass / 12 * (3 * (wheel_radius ** 2 + wheel_inner ** 2) + wheel_width ** 2)

wheels:
  front_left: {link: front_left_wheel, drive_joint: front_left_drive}
  front_right: {link: front_right_wheel, drive_joint: front_right_drive}
  rear_left: {link: rear_left_wheel, drive_joint: rear_left_drive}
  rear_right: {link: rear_right_wheel, drive_joint: rear_right_drive}
passive_joints: [rocker_left_pivot, rocker_right_pivot]
# differential: PyBullet JOINT_GEAR gearRatio +1 turns the rockers opposite ways
gear_pairs:
  - [rocker_left_pivot, rocker_right_pivot, 1.0]
# body box 0.3 m high, pivot tube axis 0.175 m below the body centre
base_height: wheel_radius + leg_length + 0.175
