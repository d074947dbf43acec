MODULE LoadcompEGM
    !
    ! loadcomp hand guiding over Externally Guided Motion (EGM), position guidance in Cartesian
    ! space, RobotWare 6.07 or later (and RobotWare 7). loadcomp (`loadcomp run`, drivers.robot
    ! type abb_egm) must be listening before this program reaches EGMRunPose. Commissioning:
    ! docs/abb_egm.md. Adapt the tool, the work object and the start pose to the cell.
    !
    ! The UdpUc device that carries EGM to the PC (Configuration > Communication > Transmission
    ! Protocol, drivers/abb/loadcomp_sio.cfg): Remote Address = the PC, Remote port number =
    ! drivers.robot.port.
    CONST string egm_device := "LOADCOMP";

    ! The TCP that loadcomp moves: loadcomp's "flange". flange_to_sensor of the cell
    ! configuration is the F/T sensor frame in this TCP frame; with tool0's frame (the mounting
    ! flange) it is the sensor's pose on the flange from its mounting drawing. The load data is the
    ! payload's: the controller's own dynamics model carries it.
    PERS tooldata loadcomp_tool := [TRUE, [[0, 0, 0], [1, 0, 0, 0]], [5, [0, 0, 50], [1, 0, 0, 0], 0, 0, 0]];
    ! The correction frame: loadcomp's base frame, here the robot's base. The poses loadcomp
    ! sends and the feedback it reads are the TCP in this frame.
    CONST pose corr_frame := [[0, 0, 0], [1, 0, 0, 0]];
    ! EGM's "sensor frame", the frame the poses are given in relative to the correction frame:
    ! the identity (this is not the F/T sensor).
    CONST pose egm_sensor_frame := [[0, 0, 0], [1, 0, 0, 0]];

    ! Where hand guiding starts (the load hanging free: loadcomp estimates the sensor offset here
    ! during the first 0.5 s).
    CONST robtarget start_pose := [[500, 0, 430], [0, 1, 0, 0], [0, 0, 0, 0], [9E9, 9E9, 9E9, 9E9, 9E9, 9E9]];

    ! Convergence band (mm, deg): EGMRunPose ends once the TCP has been inside it around the
    ! target for \CondTime. loadcomp needs EGM to run for the whole session, so \CondTime is an
    ! hour: a guided load at rest for an hour ends the session (loadcomp reports "robot stopped").
    CONST egm_minmax conv_lin := [-0.5, 0.5];
    CONST egm_minmax conv_rot := [-0.5, 0.5];

    VAR egmident egm_id;

    PROC main()
        MoveL start_pose, v100, fine, loadcomp_tool \WObj:=wobj0;
        loadcomp_guide;
    ENDPROC

    ! One hand-guiding session: EGM follows loadcomp's poses until loadcomp stops answering.
    PROC loadcomp_guide()
        EGMReset egm_id;
        EGMGetId egm_id;
        ! \CommTimeout: s without an EgmSensor before error 41822 (ERR_UDPUC_COMM, handled below).
        ! loadcomp stops answering once it has brought the load to rest (the normal end).
        EGMSetupUC ROB_1, egm_id, "default", egm_device \Pose \CommTimeout:=1;
        ! \SampleRate = drivers.robot.sample_rate (ms, a multiple of 4; rate: 1000/SampleRate).
        ! \LpFilter (Hz) is EGM's own low-pass of the poses it gets: it adds lag (about
        ! 1/(2*pi*LpFilter) s) to the 40-80 ms EGM has anyway; keep it high, loadcomp's references
        ! are smooth. \MaxSpeedDeviation bounds how fast EGM may change the robot's speed
        ! (the RobotWare manual gives its unit): set it just above what admittance.max_linear_speed
        ! and max_angular_speed need, so that it never binds in normal guiding but stops a runaway.
        EGMActPose egm_id \Tool:=loadcomp_tool \WObj:=wobj0, corr_frame, EGM_FRAME_BASE,
            egm_sensor_frame, EGM_FRAME_BASE
            \X:=conv_lin \Y:=conv_lin \Z:=conv_lin \Rx:=conv_rot \Ry:=conv_rot \Rz:=conv_rot
            \LpFilter:=20 \SampleRate:=4 \MaxPosDeviation:=1000 \MaxSpeedDeviation:=100;
        ! EGM_STOP_HOLD: when EGM ends, the robot stays where it is. Never EGM_STOP_RAMP_DOWN: it
        ! drives the robot back to where EGM started, with the operator's load.
        ! \PosCorrGain:=1: pure position guidance (0 only for speed references alone).
        EGMRunPose egm_id, EGM_STOP_HOLD \X \Y \Z \Rx \Ry \Rz \CondTime:=3600 \RampInTime:=0.05
            \PosCorrGain:=1;
        EGMReset egm_id;
    ERROR
        IF ERRNO = ERR_UDPUC_COMM THEN
            ! 41822 "No data from the UdpUc device": loadcomp ended the session (or stopped on a
            ! fault after bringing the load to rest). The robot holds its pose.
            EGMStop egm_id, EGM_STOP_HOLD;
            EGMReset egm_id;
            TPWrite "loadcomp: EGM session ended";
            RETURN;
        ENDIF
    ENDPROC
ENDMODULE
