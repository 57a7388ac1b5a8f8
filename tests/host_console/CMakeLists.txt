# The host console's parts in process (no DDS): the alarm store, the alarm board, the web server.
if(NOT FDI_HAVE_DDS)
  return()
endif()
# The console's store, in process.
fdi_add_test(alarm_store_test LIBS fdi_host_console_lib nlohmann_json::nlohmann_json)
# The console's loop with DDS in process (a domain of its own): a locked history.
fdi_add_test(host_console_app_test LIBS fdi_host_console_lib)
# The console's alarm board and web server, in process (an HTTP client on loopback).
fdi_add_test(alarm_board_test LIBS fdi_host_console_lib)
fdi_add_test(web_server_test LIBS fdi_host_console_lib nlohmann_json::nlohmann_json PkgConfig::HTTPLIB
             DEFINITIONS FDI_WEB_ROOT="${PROJECT_SOURCE_DIR}/services/host_console/web")
# The web server's connection layer alone: quota, pool, deadlines, Connection: close.
fdi_add_test(web_connections_test LIBS fdi_host_console_lib PkgConfig::HTTPLIB)
# What the web server checks of a request, alone.
fdi_add_test(web_request_test LIBS fdi_host_console_lib nlohmann_json::nlohmann_json
             PkgConfig::HTTPLIB)
find_package(OpenSSL 3 REQUIRED)
# The web console's login and TLS: accounts (scrypt), sessions and lock-out (time injected),
# the TLS files, and the server's gate over HTTPS (an httplib::SSLClient on loopback).
fdi_add_test(operator_accounts_test LIBS fdi_host_console_lib)
fdi_add_test(web_login_test LIBS fdi_host_console_lib)
fdi_add_test(tls_files_test LIBS fdi_host_console_lib OpenSSL::SSL OpenSSL::Crypto)
fdi_add_test(web_server_login_test
             LIBS fdi_host_console_lib nlohmann_json::nlohmann_json PkgConfig::HTTPLIB OpenSSL::SSL
                  OpenSSL::Crypto
             DEFINITIONS FDI_WEB_ROOT="${PROJECT_SOURCE_DIR}/services/host_console/web")
# The console's Prometheus metrics, in process.
fdi_add_test(console_metrics_test LIBS fdi_host_console_lib)
# The history's --since/--until times (ParseTimeMs, MakeHistoryQuery), in process.
fdi_add_test(history_time_test LIBS fdi_host_console_lib)
# The history's column table, its query (text options, the limit rule, AlarmStore::History),
# the `history` command and the console's terminal view, in process.
fdi_add_test(alarm_change_columns_test LIBS fdi_host_console_lib)
fdi_add_test(history_query_test LIBS fdi_host_console_lib)
fdi_add_test(history_command_test LIBS fdi_host_console_lib)
fdi_add_test(terminal_view_test LIBS fdi_host_console_lib)
