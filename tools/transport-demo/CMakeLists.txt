# bolter-transport-demo: JointState from a publisher to a subscriber on either vendor.
# run-transport-demo.sh runs a Fast DDS publisher and a Cyclone DDS subscriber, isolated.
add_executable(bolter-transport-demo transport_demo.cpp)
target_link_libraries(bolter-transport-demo PRIVATE bolter::transport fmt::fmt)
bolter_warnings(bolter-transport-demo)
