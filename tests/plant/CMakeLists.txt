# Tests of the plant emulator (issue 7): the emulated drives and F/T sensors driven with frames
# made by hal's codecs (and hal's own master-side helpers: SdoTransaction, Cia402Drive,
# NetCanOemReader, CalibrationReader), the plant on in-process buses, the command parser and
# the control socket. Time is passed in explicitly: nothing depends on the machine's timing.
mimetic_add_test(test_plant unit
  test_drive_emulator.cpp
  test_ft_sensor_emulator.cpp
  test_plant.cpp
  test_plant_command.cpp
  test_hand_contact.cpp
  test_object_dictionary.cpp
)
target_link_libraries(test_plant PRIVATE mimetic::plant)
mimetic_no_unity(test_plant.cpp)
