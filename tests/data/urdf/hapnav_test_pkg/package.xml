<?xml version="1.0"?>
<!-- A minimal ROS-style package folder so that package://hapnav_test_pkg/... resolves in tests. -->
<package format="2"><name>hapnav_test_pkg</name><version>0.0.0</version>
  <description>hapnav test meshes</description><maintainer email="none@example.com">hapnav</maintainer>
  <license>BSD-3-Clause</license></package>
