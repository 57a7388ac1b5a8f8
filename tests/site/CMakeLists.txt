# The site inventory (services/site): validation, the generated Fast DDS profiles (loaded by
# Fast DDS itself), and the fdi_site tool's exit statuses and messages.
if(NOT TARGET fdi_site_lib)
  return()
endif()
fdi_add_test(site_inventory_test LIBS fdi_site_lib)
fdi_add_test(site_profile_test LIBS fdi_site_lib fdi::services_common)
fdi_add_test(fdi_site_command_test DEPENDS fdi_site INCLUDES ${PROJECT_SOURCE_DIR}/tests/cli)
