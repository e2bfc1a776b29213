# ==== flight recorder (owner: hal/log, firmware/recorder, tools/logtool) ===========================
# The version the log's file header carries: firmware/version.* (mk/version.mk).

# The figures of docs/recorder.md, from one recorded trial of the simulated field.
.PHONY: recorder-figures
recorder-figures: $(BUILD)/bin/experiments $(BUILD)/bin/logtool
	rm -rf out/recorder && mkdir -p out/recorder
	$(BUILD)/bin/experiments --thesis --config config/soccer.ini --only 2 --record out/recorder/log \
	    --no-pictures --no-progress
	$(BUILD)/bin/logtool plot out/recorder/log --out docs/recorder_trial.png
	$(BUILD)/bin/logtool frames out/recorder/log --out out/recorder/frames
	cp out/recorder/frames/frame-000544.png docs/recorder_frame.png
# ==== end flight recorder ==========================================================================
