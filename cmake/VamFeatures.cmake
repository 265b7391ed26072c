# Optional parts of the build (tests, benchmarks, bindings) that need packages the
# library itself does not. Each is a tri-state cache option:
#   AUTO  build the part when its packages are found, and say so when they are not;
#   ON    the part is required: a missing package stops the configuration, naming it;
#   OFF   never build it.
# So a machine with only the runtime dependencies configures and builds the `vam`
# program, and the test path (`scripts/bootstrap.sh test`) asks for ON everywhere.

function(vam_feature_option name default doc)
  set(${name} ${default} CACHE STRING "${doc} (AUTO: when its packages are found; ON: required; OFF)")
  set_property(CACHE ${name} PROPERTY STRINGS AUTO ON OFF)
endfunction()

# vam_feature_wanted(<option> <out-var>): whether to look for the part's packages.
function(vam_feature_wanted name out)
  string(TOUPPER "${${name}}" value)
  if(value STREQUAL "AUTO" OR ${name})
    set(${out} TRUE PARENT_SCOPE)
  else()
    set(${out} FALSE PARENT_SCOPE)
  endif()
endfunction()

# vam_feature_resolve(<option> <found> <what> <out-var>): <out-var> is TRUE when the part
# is built. <what> names the missing package and how to get it, for the messages.
function(vam_feature_resolve name found what out)
  string(TOUPPER "${${name}}" value)
  if(NOT (value STREQUAL "AUTO" OR ${name}))
    set(${out} FALSE PARENT_SCOPE)
  elseif(found)
    set(${out} TRUE PARENT_SCOPE)
  elseif(value STREQUAL "AUTO")
    message(STATUS "${name}: ${what} not found; what needs it is not built (set ${name}=ON to require it)")
    set(${out} FALSE PARENT_SCOPE)
  else()
    message(FATAL_ERROR "${name}=${${name}} but ${what} was not found. Install it, or configure with "
                        "-D${name}=AUTO to build without that part.")
  endif()
endfunction()
