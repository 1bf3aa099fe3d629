// gyrod: the daemon. Everything is in gyrod_daemon; this file picks the real pipeline.
#include "daemon/gyrod_main.hpp"
#include "daemon/pipeline_factory.hpp"

int main(int argc, char** argv) {
  return gyrod::daemon::gyrod_main(argc, argv, gyrod::daemon::GyrodHooks{gyrod::daemon::make_pipeline, {}});
}
