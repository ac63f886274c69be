#pragma once
// The means over the healthy media that the local model reports (paper Sect. 2.3, Fig. 6): one record wherever they
// are held: the local steady state (common/local_state.h), the local model's response and state
// (runtime/local/local_model.h), a slow step's segment record (runtime/coupling/scenario_result.h) and the wall
// chemistry's summary (offline/chemistry/wall_chemistry.h). The outputs keep their keys: slow.csv's
// no_media_mean_ratio, ros_media_mean_ratio, lambda_a_media_mean (runtime/output/columns.h), the table's
// /points/no_media_mean, /points/ros_media_mean, /points/lambda_a_media_mean (common/table/table_io.cpp), and the
// local commands' media_mean_no_ratio, media_mean_ros_ratio, media_mean_lambda_a.
namespace vasotone {

struct MediaMeans {
  double no_ratio = 1.0;   // area-weighted mean over the healthy media of C_NO / C_NO^b
  double ros_ratio = 1.0;  // same for C_ROS / C_ROS^b
  double lambda_a = 0.75;  // same for the SMC active stretch lambda_a (Eq. 25)
};

}  // namespace vasotone
