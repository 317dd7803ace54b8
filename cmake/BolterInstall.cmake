# `cmake --install` and the Debian package (CPack; tools/package.sh). The layout is the one
# bolter::app finds from the running binary (common/app): PREFIX/bin, PREFIX/share/bolter (the
# deploy/ tree), PREFIX/libexec/bolter; the configuration the units read goes to /etc/bolter
# (PREFIX/etc/bolter for a prefix other than /usr), the units to PREFIX/lib/systemd/system.
set(BOLTER_INSTALL_PROGRAMS bolter-planner bolter-shaper bolter-joint-controller
  bolter-plant-emulator bolter-recorder bolter-bridge bolter-launch bolter-console bolter-bag bolter-analyze
  bolter-deploy-gen)
set(_bolter_install_targets "")
foreach(t ${BOLTER_INSTALL_PROGRAMS})
  if(TARGET ${t})
    list(APPEND _bolter_install_targets ${t})
  endif()
endforeach()
install(TARGETS ${_bolter_install_targets} RUNTIME DESTINATION bin)
install(PROGRAMS ${PROJECT_SOURCE_DIR}/tools/bolter-isolated DESTINATION libexec/bolter)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/deploy/dds ${PROJECT_SOURCE_DIR}/deploy/params
  ${PROJECT_SOURCE_DIR}/deploy/profiles
  ${PROJECT_SOURCE_DIR}/deploy/deployments ${PROJECT_SOURCE_DIR}/deploy/scenarios
  ${PROJECT_SOURCE_DIR}/deploy/plans
  DESTINATION share/bolter)
install(FILES ${PROJECT_SOURCE_DIR}/services/recorder/dds/cyclonedds-recorder.xml
  DESTINATION share/bolter/dds)
install(FILES ${PROJECT_SOURCE_DIR}/deploy/README.md DESTINATION share/doc/bolter
  RENAME deploy-README.md)
install(FILES ${PROJECT_SOURCE_DIR}/tools/package/sysusers-bolter.conf DESTINATION lib/sysusers.d
  RENAME bolter.conf)

# The single-host system's units and DDS files, generated at install time for the prefix being
# installed to (cpack installs to /usr, a plain `cmake --install` to CMAKE_INSTALL_PREFIX) by the
# one generator of unit text, bolter-deploy-gen, from deploy/deployments/system.yaml. The
# configuration files are listed as the package's conffiles.
if(TARGET bolter-deploy-gen)
  set(_gen_dir ${PROJECT_BINARY_DIR}/install-units)
  install(CODE "
    set(_prefix \"\${CMAKE_INSTALL_PREFIX}\")
    if(_prefix STREQUAL \"/usr\")
      set(_etc /etc/bolter)
    else()
      set(_etc \"\${_prefix}/etc/bolter\")
    endif()
    file(REMOVE_RECURSE \"${_gen_dir}\")
    execute_process(COMMAND \"$<TARGET_FILE:bolter-deploy-gen>\"
        \"${PROJECT_SOURCE_DIR}/deploy/deployments/system.yaml\" --out \"${_gen_dir}\"
        --prefix \"\${_prefix}\" --sysconfdir \"\${_etc}\" --target bolter.target
      RESULT_VARIABLE _rc OUTPUT_QUIET)
    if(NOT _rc EQUAL 0)
      message(FATAL_ERROR \"bolter-deploy-gen failed (\${_rc}) for deploy/deployments/system.yaml\")
    endif()
    file(INSTALL \"${_gen_dir}/local/systemd/\" DESTINATION \"\${_prefix}/lib/systemd/system\")
    file(INSTALL \"${_gen_dir}/local/etc/\" DESTINATION \"\${_etc}\")
    file(INSTALL \"${PROJECT_SOURCE_DIR}/deploy/params/\" DESTINATION \"\${_etc}/params\")
    file(GLOB_RECURSE _conf RELATIVE \"${_gen_dir}/local/etc\" \"${_gen_dir}/local/etc/*\")
    file(GLOB _params RELATIVE \"${PROJECT_SOURCE_DIR}/deploy\" \"${PROJECT_SOURCE_DIR}/deploy/params/*\")
    set(_list \"\")
    foreach(f \${_conf} \${_params})
      string(APPEND _list \"\${_etc}/\${f}\\n\")
    endforeach()
    file(WRITE \"${PROJECT_BINARY_DIR}/package/conffiles\" \"\${_list}\")
  ")
endif()

set(CPACK_PACKAGE_NAME bolter)
set(CPACK_PACKAGE_VENDOR bolter)
set(CPACK_PACKAGE_CONTACT "bolter maintainers <bolter@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "${PROJECT_DESCRIPTION}")
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_DIRECTORY ${PROJECT_BINARY_DIR}/package)
# Absolute destinations (/etc/bolter) go into the package, not onto this machine.
set(CPACK_SET_DESTDIR ON)
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_INSTALL_PREFIX /usr)
set(CPACK_GENERATOR DEB)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
# Without the debug information: the package is a tenth of the size and names no build path.
set(CPACK_STRIP_FILES ON)
set(CPACK_DEBIAN_PACKAGE_SECTION misc)
# The shared libraries' packages from dpkg-shlibdeps; bolter-isolated needs ip and unshare.
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_DEPENDS "iproute2, util-linux, passwd")
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "gnuplot-nox, systemd")
configure_file(${PROJECT_SOURCE_DIR}/tools/package/postinst ${PROJECT_BINARY_DIR}/package/postinst
  COPYONLY)
configure_file(${PROJECT_SOURCE_DIR}/tools/package/prerm ${PROJECT_BINARY_DIR}/package/prerm
  COPYONLY)
set(CPACK_DEBIAN_PACKAGE_CONTROL_EXTRA ${PROJECT_BINARY_DIR}/package/postinst
  ${PROJECT_BINARY_DIR}/package/prerm ${PROJECT_BINARY_DIR}/package/conffiles)
set(CPACK_DEBIAN_PACKAGE_CONTROL_STRICT_PERMISSION ON)
include(CPack)
