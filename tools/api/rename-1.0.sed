# The 1.0 renames (issue #19): applied once to the tree, and to any branch
# written against the 0.x names before it is merged:
#   sed -E -i -f tools/api/rename-1.0.sed FILES
s/\bc3d_analog_scaling\b([^(]|$)/c3d_channel_scaling\1/g
s/\bc3d_analog_get_scaling\b/c3d_analog_scaling/g
s/\bc3d_analog_channel_scaling\b/c3d_analog_scaling/g
s/\bc3d_get_info\b/c3d_file_info/g
s/\bc3d_get_header\b/c3d_file_header/g
s/\bc3d_plate_get\b/c3d_plate_at/g
s/\bc3d_pool_get_stats\b/c3d_pool_info/g
s/\bc3d_param_get_doubles\b/c3d_param_doubles/g
s/\bc3d_param_get_double\b/c3d_param_double/g
s/\bc3d_param_get_int\b/c3d_param_int/g
s/\bc3d_param_get_uint\b/c3d_param_uint/g
s/\bc3d_point_units\(([^()]*)\)/c3d_kind_units(\1, C3D_KIND_MARKER)/g
s/\bc3d_length_factor\(/c3d_unit_factor(C3D_KIND_MARKER, /g
s/\bc3d_diag_name\b/c3d_diagnostic_name/g
s/\bc3d_diag_code\b/c3d_diagnostic_code/g
s/\bc3d_stream_read_frames\b/c3d_stream_read/g
s/\bc3d_free\(([^,()]+|[a-z_]+\([^()]*\)), /c3d_free(/g
s/\bcli_run_jobs_ex\b/cli_run_jobs/g
s/\bcli_processor_name\b|\bpyc3d_processor_name\b/c3d_processor_name/g
s/\bcli_storage_name\b|\bpyc3d_storage_name\b/c3d_storage_name/g
s/\bcli_type_name\b/c3d_type_name/g
s/\bpyc3d_status_name\b/c3d_status_name/g
