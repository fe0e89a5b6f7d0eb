MODULE OvicutLink
  !***********************************************************************
  ! ovicut robot link, robot side (docs/robot-link.md is the reference).
  !
  ! The link's CAN frames reach this controller through its fieldbus: a
  ! CAN/DeviceNet or CAN/EtherNet-IP gateway maps each frame id to a block
  ! of I/O (docs/robot-link.md, "Signal map"):
  !   inputs  (frames from ovicut): gi<X>Lo = data bytes 0..3, gi<X>Hi =
  !           bytes 4..7 (32-bit group signals, byte 0 in the low bits), and
  !           di<X>New toggling once per frame;
  !   outputs (frames to ovicut):   go<X>Lo / go<X>Hi, and do<X>Send: every
  !           toggle queues one frame in the gateway's output FIFO.
  ! PathData arrives through an input FIFO: one entry at a time, the next
  ! one after a pulse on doPdAck.
  ! Every frame carries a CRC-8 (byte 7) and sequence numbers; both are
  ! checked here, so that a gateway or wiring fault cannot forge a command.
  !
  ! Commands: GoScanPose k, GoCalibPose k, RunPath j, Park, Sterilise ms,
  ! Stop, ResetFault, RequestPose, Retract.
  ! Retract before park: a cut (odd path id) stopped with the blade in the
  ! carcass is left only along the cut's retract direction (its last
  ! robtarget minus the one before), as far, at vRetract; Park and Sterilise
  ! retract first, scan and calibration poses and paths are refused. Scan poses (tool0 in wobj0) and
  ! calibration joints are read at start-up from HOME:/ovicut/, written by
  ! the plant engineer from the same cell configuration ovicut runs.
  ! Cut paths are downloaded into cutPath{} (robtargets of tCutter in wobj0,
  ! which is {O2}, the cutting robot's base).
  !
  ! The robot's safety (E-stop chain, SafeMove) is untouched by this module.
  !***********************************************************************

  ! ---- cell configuration: keep equal to the [*_link] section ------------
  CONST num nodeId := 1;          ! node_id, 1..15
  CONST num frameBase := 256;     ! frame_base_id (0x100)
  CONST num hbPeriod := 0.1;      ! heartbeat_period_ms / 1000
  CONST num hbTimeout := 0.5;     ! heartbeat_timeout_ms / 1000
  CONST num maxWp := 400;         ! capacity.max_waypoints_per_cut

  ! ---- motion data ---------------------------------------------------------
  PERS tooldata tCutter := [TRUE, [[0, 0, 350], [1, 0, 0, 0]], [5, [0, 0, 100], [1, 0, 0, 0], 0, 0, 0]];
  PERS jointtarget parkJoints := [[0, 0, 0, 0, 30, 0], [9E9, 9E9, 9E9, 9E9, 9E9, 9E9]];
  VAR speeddata speedPath := [250, 500, 5000, 1000];   ! cut_robot.speed_mm_s
  VAR zonedata zonePath := z1;                           ! cut_robot.zone_mm
  VAR speeddata speedMove := v1000;
  VAR speeddata vRetract := [60, 500, 5000, 1000];    ! a quarter of speedPath
  CONST num maxPoses := 32;
  VAR robtarget scanPoses{maxPoses};
  VAR jointtarget calibJoints{maxPoses};
  VAR num nScanPoses := 0;
  VAR num nCalibPoses := 0;

  ! ---- link constants --------------------------------------------------------
  CONST num FN_COMMAND := 0;
  CONST num FN_ACK := 1;
  CONST num FN_STATUS := 2;
  CONST num FN_CTRL_HB := 3;
  CONST num FN_PATH_CTRL := 4;
  CONST num FN_PATH_ACK := 5;
  CONST num FN_POSE := 6;
  CONST num FN_PATH_DATA := 7;

  CONST num CMD_GO_SCAN := 1;
  CONST num CMD_GO_CALIB := 2;
  CONST num CMD_RUN_PATH := 3;
  CONST num CMD_PARK := 4;
  CONST num CMD_STERILISE := 5;
  CONST num CMD_STOP := 6;
  CONST num CMD_RESET_FAULT := 7;
  CONST num CMD_REQUEST_POSE := 8;
  CONST num CMD_RETRACT := 9;

  CONST num ACK_ACCEPTED := 0;
  CONST num ACK_BUSY := 1;
  CONST num ACK_NOT_READY := 2;
  CONST num ACK_BAD_ARG := 3;
  CONST num ACK_FAULTED := 4;
  CONST num ACK_NO_PATH := 5;
  CONST num ACK_UNKNOWN := 6;
  CONST num ACK_REFUSED := 7;

  CONST num PATH_OK := 0;
  CONST num PATH_CRC := 1;
  CONST num PATH_COUNT := 2;
  CONST num PATH_SEQUENCE := 3;
  CONST num PATH_CAPACITY := 4;
  CONST num PATH_BUSY := 5;
  CONST num PATH_NO_BEGIN := 6;

  CONST num FAULT_CTRL_HB := 1;
  CONST num FAULT_MID_PATH := 2;

  ! ---- state -------------------------------------------------------------------
  VAR intnum iCmd;
  VAR intnum iHb;
  VAR intnum iPc;
  VAR intnum iPd;
  VAR intnum iTick;
  VAR intnum iProg;
  VAR triggdata trigProg;
  VAR errnum ERR_OVC_STOP := -1;
  VAR clock hbClock;

  VAR byte rx{8};          ! the frame being decoded
  VAR byte tx{8};          ! the frame being sent
  VAR num session := 0;
  VAR num ctrlHbCounter := 0;
  VAR bool ctrlAlive := FALSE;
  VAR num lastSeq := 0;
  VAR num lastAcceptedSeq := 0;
  VAR byte lastAck{8};
  VAR bool haveLastAck := FALSE;
  VAR num statusCounter := 0;
  VAR num poseSeq := 0;

  VAR bool cmdPending := FALSE;
  VAR num pendCmd := 0;
  VAR dnum pendArg := 0;
  VAR bool busy := FALSE;
  VAR bool moving := FALSE;
  VAR bool inPosition := TRUE;
  VAR bool pathDone := FALSE;
  VAR num faultCode := 0;
  VAR num target := 0;
  VAR num progress := 0;

  ! Path storage: wire values (um, quaternion * 1e9) and the robtargets.
  VAR dnum wpVal{maxWp, 7};
  VAR robtarget cutPath{maxWp};
  VAR num nPath := 0;
  VAR num pathId := -1;
  VAR bool pathLoaded := FALSE;
  VAR bool bladeIn := FALSE;      ! a cut started and not at its retract
  VAR bool rxActive := FALSE;
  VAR bool rxBroken := FALSE;
  VAR num rxTransfer := 0;
  VAR num rxPath := 0;
  VAR num rxCount := 0;
  VAR num rxNext := 0;
  VAR byte lastPathAck{8};
  VAR bool havePathAck := FALSE;

  !*******************************************************************************
  PROC main()
    Init;
    WHILE TRUE DO
      IF cmdPending THEN
        cmdPending := FALSE;
        RunCommand pendCmd, pendArg;
      ENDIF
      WaitTime 0.004;
    ENDWHILE
  ENDPROC

  PROC Init()
    BookErrNo ERR_OVC_STOP;
    LoadPoses;
    ConfJ \Off;
    ConfL \Off;
    ClkReset hbClock;
    ClkStart hbClock;
    IDelete iCmd;
    IDelete iHb;
    IDelete iPc;
    IDelete iPd;
    IDelete iTick;
    IDelete iProg;
    CONNECT iCmd WITH trCommand;
    ISignalDI diCmdNew, edge, iCmd;
    CONNECT iHb WITH trHeartbeat;
    ISignalDI diHbNew, edge, iHb;
    CONNECT iPc WITH trPathControl;
    ISignalDI diPcNew, edge, iPc;
    CONNECT iPd WITH trPathData;
    ISignalDI diPdNew, edge, iPd;
    CONNECT iTick WITH trTick;
    ITimer hbPeriod, iTick;
    CONNECT iProg WITH trProgress;
    TriggInt trigProg, 0 \Start, iProg;
    SetDO doPathStarted, 0;
    SetDO doPathDone, 0;
    SendStatus;
  ENDPROC

  ! Scan poses: one robtarget per line (x y z q1 q2 q3 q4, mm), calibration
  ! joints: six angles per line (deg); files written from the cell configuration.
  PROC LoadPoses()
    VAR iodev f;
    VAR num v{7};
    nScanPoses := 0;
    Open "HOME:/ovicut/scan_poses.txt", f \Read;
    WHILE nScanPoses < maxPoses DO
      FOR i FROM 1 TO 7 DO
        v{i} := ReadNum(f \Delim:=" ");
      ENDFOR
      IF v{7} = EOF_NUM THEN
        GOTO scanDone;
      ENDIF
      Incr nScanPoses;
      scanPoses{nScanPoses} := [[v{1}, v{2}, v{3}], NOrient([v{4}, v{5}, v{6}, v{7}]), [0, 0, 0, 0], [9E9, 9E9, 9E9, 9E9, 9E9, 9E9]];
    ENDWHILE
    scanDone:
    Close f;
    nCalibPoses := 0;
    Open "HOME:/ovicut/calib_joints.txt", f \Read;
    WHILE nCalibPoses < maxPoses DO
      FOR i FROM 1 TO 6 DO
        v{i} := ReadNum(f \Delim:=" ");
      ENDFOR
      IF v{6} = EOF_NUM THEN
        GOTO calibDone;
      ENDIF
      Incr nCalibPoses;
      calibJoints{nCalibPoses} := [[v{1}, v{2}, v{3}, v{4}, v{5}, v{6}], [9E9, 9E9, 9E9, 9E9, 9E9, 9E9]];
    ENDWHILE
    calibDone:
    Close f;
  ERROR
    IF ERRNO = ERR_FILEOPEN THEN
      ! No file: this robot has no poses of that kind (e.g. the cutting robot
      ! has no scan poses). Commands for them are answered BadArgument.
      TRYNEXT;
    ENDIF
  ENDPROC

  !*******************************************************************************
  ! Motion: runs in the main loop. Stop (from a TRAP) ends it by the long jump
  ! ERR_OVC_STOP into this routine's error handler.
  PROC RunCommand(num cmd, dnum arg)
    VAR num k;
    busy := TRUE;
    moving := TRUE;
    inPosition := FALSE;
    pathDone := FALSE;
    SendStatus;
    TEST cmd
    CASE CMD_GO_SCAN:
      k := DnumToNum(arg) + 1;
      MoveJ scanPoses{k}, speedMove, fine, tool0 \WObj:=wobj0;
    CASE CMD_GO_CALIB:
      k := DnumToNum(arg) + 1;
      MoveAbsJ calibJoints{k}, speedMove, fine, tool0;
    CASE CMD_RUN_PATH:
      progress := 0;
      MoveJ cutPath{1}, speedMove, fine, tCutter \WObj:=wobj0;
      progress := 1;
      bladeIn := (pathId MOD 2) = 1;   ! odd ids are cuts: the blade enters
      SetDO doPathStarted, 1;
      SetDO doPathDone, 0;
      FOR i FROM 2 TO nPath - 1 DO
        TriggL cutPath{i}, speedPath, trigProg, zonePath, tCutter \WObj:=wobj0;
      ENDFOR
      IF nPath > 1 THEN
        TriggL cutPath{nPath}, speedPath, trigProg, fine, tCutter \WObj:=wobj0;
      ENDIF
      WaitRob \InPos;
      progress := nPath;
      bladeIn := FALSE;
      SetDO doPathStarted, 0;
      SetDO doPathDone, 1;
      pathDone := TRUE;
    CASE CMD_RETRACT:
      Retract;
    CASE CMD_PARK:
      Retract;
      MoveAbsJ parkJoints, speedMove, fine, tool0;
    CASE CMD_STERILISE:
      Retract;
      MoveAbsJ parkJoints, speedMove, fine, tool0;
      moving := FALSE;
      inPosition := TRUE;
      SendStatus;
      WaitTime DnumToNum(arg) / 1000;
    ENDTEST
    moving := FALSE;
    busy := FALSE;
    inPosition := TRUE;
    SendStatus;
    SendPose;
  ERROR (ERR_OVC_STOP)
    ! Stopped (Stop command, our heartbeat lost, a fault): the path is abandoned.
    IF ERRNO = ERR_OVC_STOP THEN
      moving := FALSE;
      busy := FALSE;
      inPosition := FALSE;
      SetDO doPathStarted, 0;
      SendStatus;
      RETURN;
    ENDIF
  ENDPROC

  TRAP trProgress
    Incr progress;
  ENDTRAP

  !*******************************************************************************
  ! Frame reception (TRAPs). Every frame: CRC-8 over the id and bytes 0..6.

  TRAP trCommand
    VAR num seq;
    VAR num cmd;
    VAR num sess;
    VAR dnum arg;
    VAR num res;
    IF NOT ReadFrame(giCmdLo, giCmdHi, FN_COMMAND) THEN
      RETURN;
    ENDIF
    seq := rx{1};
    cmd := rx{2};
    sess := rx{3};
    arg := GetU32(4);
    IF seq = 0 OR cmd = 0 OR cmd > 9 OR sess = 0 OR arg >= 2147483648 THEN
      RETURN;
    ENDIF
    IF sess <> session THEN
      SendAck seq, cmd, ACK_NOT_READY, sess;
      RETURN;
    ENDIF
    IF lastSeq <> 0 AND seq = lastSeq THEN
      ! A retry or a duplicate: the same answer, never a second execution.
      IF haveLastAck AND lastAck{2} = cmd THEN
        SendBytes lastAck, FN_ACK;
      ENDIF
      RETURN;
    ENDIF
    IF lastSeq <> 0 AND NOT SeqNewer(seq, lastSeq) THEN
      RETURN;   ! reordered or replayed
    ENDIF
    lastSeq := seq;
    res := ACK_ACCEPTED;
    TEST cmd
    CASE CMD_STOP:
      SendAckKeep seq, cmd, ACK_ACCEPTED, sess;
      cmdPending := FALSE;
      StopNow;
    CASE CMD_RESET_FAULT:
      faultCode := 0;
    CASE CMD_REQUEST_POSE:
      IF moving THEN
        res := ACK_BUSY;
      ELSE
        SendPose;
      ENDIF
    DEFAULT:
      IF faultCode <> 0 THEN
        res := ACK_FAULTED;
      ELSEIF NOT ctrlAlive THEN
        res := ACK_NOT_READY;
      ELSEIF busy OR cmdPending THEN
        res := ACK_BUSY;
      ELSEIF cmd = CMD_GO_SCAN AND arg >= nScanPoses THEN
        res := ACK_BAD_ARG;
      ELSEIF cmd = CMD_GO_CALIB AND arg >= nCalibPoses THEN
        res := ACK_BAD_ARG;
      ELSEIF cmd = CMD_RUN_PATH AND (NOT pathLoaded OR arg <> pathId) THEN
        res := ACK_NO_PATH;
      ELSEIF bladeIn AND (cmd = CMD_GO_SCAN OR cmd = CMD_GO_CALIB OR cmd = CMD_RUN_PATH) THEN
        res := ACK_REFUSED;   ! the blade is in the carcass: Retract (or Park) first
      ELSE
        pendCmd := cmd;
        pendArg := arg;
        target := DnumToNum(arg);
        IF cmd = CMD_PARK OR cmd = CMD_STERILISE THEN
          target := 0;
        ENDIF
        cmdPending := TRUE;
      ENDIF
    ENDTEST
    IF res = ACK_ACCEPTED THEN
      lastAcceptedSeq := seq;
    ENDIF
    IF cmd <> CMD_STOP THEN
      SendAckKeep seq, cmd, res, sess;
    ENDIF
    SendStatus;
  ENDTRAP

  TRAP trHeartbeat
    VAR num counter;
    IF NOT ReadFrame(giHbLo, giHbHi, FN_CTRL_HB) THEN
      RETURN;
    ENDIF
    counter := rx{1};
    IF rx{2} = 0 OR rx{3} > 1 OR rx{4} <> 0 OR rx{5} <> 0 OR rx{6} <> 0 OR rx{7} <> 0 THEN
      RETURN;
    ENDIF
    IF ctrlAlive AND rx{2} = session AND NOT SeqNewer(counter, ctrlHbCounter) THEN
      RETURN;   ! late or duplicated
    ENDIF
    IF rx{2} <> session THEN
      session := rx{2};
      lastSeq := 0;   ! a new controller run
    ENDIF
    ctrlHbCounter := counter;
    ctrlAlive := TRUE;
    ClkReset hbClock;
    ClkStart hbClock;
  ENDTRAP

  TRAP trTick
    ! The watchdog on ovicut's heartbeat, and the periodic status (= our heartbeat).
    IF ctrlAlive AND ClkRead(hbClock) > hbTimeout THEN
      ctrlAlive := FALSE;
      IF moving THEN
        faultCode := FAULT_CTRL_HB;
        StopNow;
      ENDIF
    ENDIF
    SendStatus;
  ENDTRAP

  TRAP trPathControl
    VAR num op;
    VAR num xfer;
    VAR num j;
    VAR dnum crcWant;
    VAR dnum crcGot;
    VAR num res;
    IF NOT ReadFrame(giPcLo, giPcHi, FN_PATH_CTRL) THEN
      RETURN;
    ENDIF
    op := rx{1};
    xfer := rx{2};
    j := rx{3};
    IF xfer = 0 THEN
      RETURN;
    ENDIF
    TEST op
    CASE 1:
      ! Begin
      IF rxActive AND xfer = rxTransfer THEN
        RETURN;
      ENDIF
      rxCount := rx{4} + 256 * rx{5};
      IF moving AND pendCmd = CMD_RUN_PATH THEN
        SendPathAck xfer, j, PATH_BUSY, 0;
        RETURN;
      ENDIF
      IF rxCount = 0 OR rxCount > maxWp THEN
        SendPathAck xfer, j, PATH_CAPACITY, 0;
        RETURN;
      ENDIF
      pathLoaded := FALSE;
      rxActive := TRUE;
      rxBroken := FALSE;
      havePathAck := FALSE;
      rxTransfer := xfer;
      rxPath := j;
      rxNext := 0;
    CASE 2:
      ! End
      IF havePathAck AND xfer = lastPathAck{1} AND j = lastPathAck{2} THEN
        SendBytes lastPathAck, FN_PATH_ACK;
        RETURN;
      ENDIF
      IF NOT rxActive OR xfer <> rxTransfer OR j <> rxPath THEN
        SendPathAck xfer, j, PATH_NO_BEGIN, 0;
        RETURN;
      ENDIF
      crcWant := GetU32(4);
      crcGot := PathCrc(rxNext DIV 7);
      res := PATH_OK;
      IF rxBroken THEN
        res := PATH_SEQUENCE;
      ELSEIF rxNext <> rxCount * 7 THEN
        res := PATH_COUNT;
      ELSEIF crcGot <> crcWant THEN
        res := PATH_CRC;
      ENDIF
      IF res = PATH_OK THEN
        BuildPath rxCount;
        nPath := rxCount;
        pathId := j;
        pathLoaded := TRUE;
      ENDIF
      rxActive := FALSE;
      SendPathAck xfer, j, res, crcGot;
      lastPathAck := tx;
      havePathAck := TRUE;
    CASE 3:
      rxActive := FALSE;
    ENDTEST
  ENDTRAP

  TRAP trPathData
    VAR num w;
    VAR num wp;
    VAR num el;
    VAR num k;
    VAR dnum v;
    IF ReadFrame(giPdLo, giPdHi, FN_PATH_DATA) THEN
      w := rx{1} + 256 * rx{2};
      wp := w DIV 8;
      el := w MOD 8;
      v := GetU32(3);
      IF rxActive AND rx{7} = rxTransfer AND el < 7 THEN
        k := wp * 7 + el;
        IF k = rxNext AND k < rxCount * 7 THEN
          wpVal{wp + 1, el + 1} := v;
          Incr rxNext;
        ELSEIF k + 1 = rxNext AND wpVal{wp + 1, el + 1} = v THEN
          ! the frame just taken, again: harmless
        ELSE
          rxBroken := TRUE;   ! a gap or a frame out of order
        ENDIF
      ENDIF
    ENDIF
    PulseDO \PLength:=0.01, doPdAck;   ! the gateway's FIFO presents the next entry
  ENDTRAP

  !*******************************************************************************
  ! Out of the carcass along the interrupted cut's retract direction, at
  ! reduced speed, keeping the tool's orientation; nothing when the blade is out.
  PROC Retract()
    VAR robtarget p;
    VAR pos dir;
    IF NOT bladeIn OR nPath < 2 THEN
      RETURN;
    ENDIF
    dir := cutPath{nPath}.trans - cutPath{nPath - 1}.trans;
    p := CRobT(\Tool:=tCutter \WObj:=wobj0);
    p.trans := p.trans + dir;
    MoveL p, vRetract, fine, tCutter \WObj:=wobj0;
    bladeIn := FALSE;
  ENDPROC

  !*******************************************************************************
  PROC StopNow()
    StopMove;
    ClearPath;
    StartMove;
    IF moving AND pendCmd = CMD_RUN_PATH AND faultCode = 0 AND progress < nPath THEN
      pathDone := FALSE;
    ENDIF
    IF moving THEN
      RAISE ERR_OVC_STOP;   ! long jump into RunCommand's handler
    ENDIF
  ENDPROC

  ! Path values -> robtargets of tCutter in wobj0 ({O2}).
  PROC BuildPath(num n)
    VAR orient q;
    FOR i FROM 1 TO n DO
      q := NOrient([DnumToNum(S32(wpVal{i, 4})) / 1E9, DnumToNum(S32(wpVal{i, 5})) / 1E9,
                    DnumToNum(S32(wpVal{i, 6})) / 1E9, DnumToNum(S32(wpVal{i, 7})) / 1E9]);
      cutPath{i} := [[DnumToNum(S32(wpVal{i, 1})) / 1000, DnumToNum(S32(wpVal{i, 2})) / 1000,
                      DnumToNum(S32(wpVal{i, 3})) / 1000], q, [0, 0, 0, 0], [9E9, 9E9, 9E9, 9E9, 9E9, 9E9]];
    ENDFOR
  ENDPROC

  FUNC dnum PathCrc(num n)
    VAR dnum c := 4294967295;
    FOR i FROM 1 TO n DO
      FOR e FROM 1 TO 7 DO
        c := Crc32Word(c, wpVal{i, e});
      ENDFOR
    ENDFOR
    RETURN BitXOrDnum(c, 4294967295);
  ENDFUNC

  ! CRC-32/ISO-HDLC of one 32-bit value, little-endian bytes.
  FUNC dnum Crc32Word(dnum crc, dnum u)
    VAR dnum c;
    c := crc;
    FOR b FROM 0 TO 3 DO
      c := BitXOrDnum(c, BitAndDnum(BitRShDnum(u, 8 * b), 255));
      FOR k FROM 1 TO 8 DO
        IF BitAndDnum(c, 1) <> 0 THEN
          c := BitXOrDnum(BitRShDnum(c, 1), 3988292384);   ! 0xEDB88320
        ELSE
          c := BitRShDnum(c, 1);
        ENDIF
      ENDFOR
    ENDFOR
    RETURN c;
  ENDFUNC

  !*******************************************************************************
  ! Frame helpers.

  FUNC num FrameId(num fn)
    RETURN frameBase + 16 * fn + nodeId;
  ENDFUNC

  ! CRC-8/AUTOSAR (poly 0x2F, init 0xFF, xorout 0xFF) over id (2 bytes, big-endian) + bytes 1..7.
  FUNC byte Crc8(byte d{*}, num id)
    VAR byte c := 255;
    VAR byte v;
    FOR i FROM 0 TO 8 DO
      IF i = 0 THEN
        v := id DIV 256;
      ELSEIF i = 1 THEN
        v := id MOD 256;
      ELSE
        v := d{i - 1};
      ENDIF
      c := BitXOr(c, v);
      FOR b FROM 1 TO 8 DO
        IF BitAnd(c, 128) <> 0 THEN
          c := BitXOr(BitLSh(c, 1), 47);
        ELSE
          c := BitLSh(c, 1);
        ENDIF
      ENDFOR
    ENDFOR
    RETURN BitXOr(c, 255);
  ENDFUNC

  ! Reads a frame's two 32-bit groups into rx{1..8}; TRUE if its CRC-8 is right.
  FUNC bool ReadFrame(VAR signalgi lo, VAR signalgi hi, num fn)
    VAR dnum a;
    VAR dnum b;
    a := GInputDnum(lo);
    b := GInputDnum(hi);
    FOR i FROM 0 TO 3 DO
      rx{i + 1} := DnumToNum(BitAndDnum(BitRShDnum(a, 8 * i), 255));
      rx{i + 5} := DnumToNum(BitAndDnum(BitRShDnum(b, 8 * i), 255));
    ENDFOR
    RETURN Crc8(rx, FrameId(fn)) = rx{8};
  ENDFUNC

  FUNC dnum GetU32(num at)
    ! bytes at..at+3 of rx (1-based), little-endian
    RETURN rx{at} + 256 * rx{at + 1} + 65536 * rx{at + 2} + 16777216 * NumToDnum(rx{at + 3});
  ENDFUNC

  FUNC dnum S32(dnum u)
    IF u >= 2147483648 THEN
      RETURN u - 4294967296;
    ENDIF
    RETURN u;
  ENDFUNC

  PROC PutU32(num at, dnum v)
    VAR dnum u;
    u := v;
    IF u < 0 THEN
      u := u + 4294967296;
    ENDIF
    FOR i FROM 0 TO 3 DO
      tx{at + i} := DnumToNum(BitAndDnum(BitRShDnum(u, 8 * i), 255));
    ENDFOR
  ENDPROC

  PROC ClearTx()
    FOR i FROM 1 TO 8 DO
      tx{i} := 0;
    ENDFOR
  ENDPROC

  ! Adds the CRC-8 and queues tx as a frame of function fn.
  PROC SendBytes(byte d{*}, num fn)
    VAR dnum lo;
    VAR dnum hi;
    lo := d{1} + 256 * d{2} + 65536 * d{3} + 16777216 * NumToDnum(d{4});
    hi := d{5} + 256 * d{6} + 65536 * d{7} + 16777216 * NumToDnum(Crc8(d, FrameId(fn)));
    TEST fn
    CASE FN_ACK:
      SetGO goAckLo, lo;
      SetGO goAckHi, hi;
      InvertDO doAckSend;
    CASE FN_STATUS:
      SetGO goStLo, lo;
      SetGO goStHi, hi;
      InvertDO doStSend;
    CASE FN_PATH_ACK:
      SetGO goPaLo, lo;
      SetGO goPaHi, hi;
      InvertDO doPaSend;
    CASE FN_POSE:
      SetGO goPoLo, lo;
      SetGO goPoHi, hi;
      InvertDO doPoSend;
    ENDTEST
  ENDPROC

  PROC SendAck(num seq, num cmd, num res, num sess)
    ClearTx;
    tx{1} := seq;
    tx{2} := cmd;
    tx{3} := res;
    tx{4} := sess;
    SendBytes tx, FN_ACK;
  ENDPROC

  ! An ack kept for repeats of the same command.
  PROC SendAckKeep(num seq, num cmd, num res, num sess)
    SendAck seq, cmd, res, sess;
    lastAck := tx;
    lastAck{8} := Crc8(tx, FrameId(FN_ACK));
    haveLastAck := TRUE;
  ENDPROC

  PROC SendPathAck(num xfer, num j, num res, dnum crc)
    ClearTx;
    tx{1} := xfer;
    tx{2} := j;
    tx{3} := res;
    PutU32 4, crc;
    SendBytes tx, FN_PATH_ACK;
  ENDPROC

  PROC SendStatus()
    VAR byte bits := 0;
    IF ctrlAlive AND faultCode = 0 THEN bits := BitOr(bits, 1); ENDIF
    IF moving THEN bits := BitOr(bits, 2); ENDIF
    IF inPosition AND NOT moving AND NOT busy THEN bits := BitOr(bits, 4); ENDIF
    IF InSafeZone() THEN bits := BitOr(bits, 8); ENDIF
    IF pathDone THEN bits := BitOr(bits, 16); ENDIF
    IF faultCode <> 0 THEN bits := BitOr(bits, 32); ENDIF
    IF pathLoaded THEN bits := BitOr(bits, 64); ENDIF
    IF busy THEN bits := BitOr(bits, 128); ENDIF
    ClearTx;
    tx{1} := statusCounter;
    tx{2} := bits;
    tx{3} := faultCode;
    tx{4} := lastAcceptedSeq;
    tx{5} := target MOD 256;
    tx{6} := progress MOD 256;
    tx{7} := progress DIV 256;
    SendBytes tx, FN_STATUS;
    statusCounter := (statusCounter + 1) MOD 256;
    SetDO doReady, BitAnd(bits, 1) DIV 1;
    SetDO doMoving, BitAnd(bits, 2) DIV 2;
    SetDO doInPos, BitAnd(bits, 4) DIV 4;
    SetDO doSafeZone, BitAnd(bits, 8) DIV 8;
    SetDO doFault, BitAnd(bits, 32) DIV 32;
  ENDPROC

  FUNC bool InSafeZone()
    VAR jointtarget j;
    IF moving THEN
      RETURN FALSE;
    ENDIF
    j := CJointT();
    RETURN Abs(j.robax.rax_1 - parkJoints.robax.rax_1) < 0.5 AND Abs(j.robax.rax_2 - parkJoints.robax.rax_2) < 0.5
       AND Abs(j.robax.rax_3 - parkJoints.robax.rax_3) < 0.5 AND Abs(j.robax.rax_4 - parkJoints.robax.rax_4) < 0.5
       AND Abs(j.robax.rax_5 - parkJoints.robax.rax_5) < 0.5 AND Abs(j.robax.rax_6 - parkJoints.robax.rax_6) < 0.5;
  ENDFUNC

  ! The flange (tool0) in wobj0 as 8 Pose frames: um, quaternion * 1e9, CRC-32.
  PROC SendPose()
    VAR robtarget p;
    VAR dnum v{7};
    VAR dnum c := 4294967295;
    VAR num s := 1;
    p := CRobT(\Tool:=tool0 \WObj:=wobj0);
    IF p.rot.q1 < 0 THEN
      s := -1;
    ENDIF
    v{1} := NumToDnum(Round(p.trans.x * 1000));
    v{2} := NumToDnum(Round(p.trans.y * 1000));
    v{3} := NumToDnum(Round(p.trans.z * 1000));
    v{4} := NumToDnum(Round(s * p.rot.q1 * 1E9));
    v{5} := NumToDnum(Round(s * p.rot.q2 * 1E9));
    v{6} := NumToDnum(Round(s * p.rot.q3 * 1E9));
    v{7} := NumToDnum(Round(s * p.rot.q4 * 1E9));
    poseSeq := poseSeq MOD 255 + 1;
    FOR k FROM 1 TO 7 DO
      ClearTx;
      tx{1} := poseSeq;
      tx{2} := k - 1;
      PutU32 3, v{k};
      SendBytes tx, FN_POSE;
      IF v{k} < 0 THEN
        c := Crc32Word(c, v{k} + 4294967296);
      ELSE
        c := Crc32Word(c, v{k});
      ENDIF
    ENDFOR
    ClearTx;
    tx{1} := poseSeq;
    tx{2} := 7;
    PutU32 3, BitXOrDnum(c, 4294967295);
    SendBytes tx, FN_POSE;
  ENDPROC

  FUNC bool SeqNewer(num b, num a)
    VAR num d;
    d := (b - a + 256) MOD 256;
    RETURN d >= 1 AND d <= 127;
  ENDFUNC

ENDMODULE
